// What the Delaunay and the constrained triangulation share: points into a CGAL triangulation, found
// duplicates out. Private to triangulate/ (the layer that may include CGAL's triangulations).
#pragma once
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Spatial_sort_traits_adapter_2.h>
#include <CGAL/property_map.h>
#include <CGAL/spatial_sort.h>

#include <algorithm>
#include <limits>
#include <numeric>
#include <string>
#include <utility>
#include <vector>

#include "core/duplicates.h"
#include "core/error.h"
#include "core/progress.h"
#include "core/tin.h"

namespace tinopt::cgal_points {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
struct Id {
  Index id = kNone;  // explicit default: the base class leaves a plain int uninitialised
};

// CGAL's own range insertion, unrolled so that each duplicate is seen as it is found: Hilbert order, the
// previous vertex's face as hint. New vertices get their input index as id; progress runs up to `upto`.
template <class T>
std::vector<DuplicatePair> insert_points(T& t, const std::vector<Vec3>& points, const ProgressFn& progress,
                                         double upto) {
  const std::size_t n = points.size();
  if (n == 0) return {};  // make_property_map would take the address of an empty vector's first element
  std::vector<K::Point_2> xy;
  xy.reserve(n);
  for (const Vec3& p : points) xy.emplace_back(p.x, p.y);
  std::vector<std::size_t> order(n);  // size_t: the key type of CGAL's pointer property map
  std::iota(order.begin(), order.end(), std::size_t{0});
  using Map = CGAL::Pointer_property_map<K::Point_2>::const_type;
  CGAL::spatial_sort(order.begin(), order.end(),
                     CGAL::Spatial_sort_traits_adapter_2<K, Map>(CGAL::make_property_map(std::as_const(xy))));
  std::vector<DuplicatePair> duplicates;
  typename T::Face_handle hint;
  const std::size_t tick = std::max<std::size_t>(n / 100, 1);
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t i = order[k];
    const typename T::Vertex_handle v = t.insert(xy[i], hint);
    if (v->info().id == kNone)
      v->info().id = static_cast<Index>(i);
    else
      duplicates.push_back({i, static_cast<std::size_t>(v->info().id)});
    hint = v->face();
    if (progress && k % tick == 0) progress(upto * static_cast<double>(k) / static_cast<double>(n));
  }
  return duplicates;
}

// Throws Error when fewer than 3 points were given or the triangulation has no triangle.
inline void check_count(std::size_t n) {
  if (n < 3) throw Error("need at least 3 points to triangulate, got " + std::to_string(n));
  if (n > static_cast<std::size_t>(std::numeric_limits<Index>::max() / 2))
    throw Error("too many points for 32-bit indices: " + std::to_string(n));
}
template <class T>
void check_dimension(const T& t, std::size_t duplicates) {
  if (t.dimension() >= 2) return;
  if (t.number_of_vertices() < 3)
    throw Error("need at least 3 distinct points to triangulate, got " + std::to_string(t.number_of_vertices()) +
                " (after merging " + std::to_string(duplicates) + " duplicates)");
  throw Error("all " + std::to_string(t.number_of_vertices()) +
              " distinct points are collinear in XY: no triangle can be formed");
}

}  // namespace tinopt::cgal_points
