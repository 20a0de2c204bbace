// The only translation unit (with predicates.cpp) that includes CGAL's triangulation headers.
#include "triangulate/delaunay.h"

#include <CGAL/Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Spatial_sort_traits_adapter_2.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>
#include <CGAL/property_map.h>
#include <CGAL/spatial_sort.h>

#include <chrono>
#include <numeric>
#include <utility>

#include "core/error.h"

namespace tinopt {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
struct Id {
  Index id = kNone;  // explicit default: the base class leaves a plain int uninitialised
};
using Vb = CGAL::Triangulation_vertex_base_with_info_2<Id, K>;
using Fb = CGAL::Triangulation_face_base_with_info_2<Id, K>;
using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
using Dt = CGAL::Delaunay_triangulation_2<K, Tds>;

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

TriangulateResult triangulate(std::vector<Vec3> points, const TriangulateOptions& options,
                              const ProgressFn& progress) {
  const std::size_t n = points.size();
  if (n < 3) throw Error("need at least 3 points to triangulate, got " + std::to_string(n));
  if (n > static_cast<std::size_t>(std::numeric_limits<Index>::max() / 2))
    throw Error("too many points for 32-bit indices: " + std::to_string(n));
  const auto t0 = std::chrono::steady_clock::now();

  std::vector<K::Point_2> xy;
  xy.reserve(n);
  for (const Vec3& p : points) xy.emplace_back(p.x, p.y);
  // CGAL's own range insertion, unrolled so that each duplicate is seen as it is found.
  std::vector<std::size_t> order(n);  // size_t: the key type of CGAL's pointer property map
  std::iota(order.begin(), order.end(), std::size_t{0});
  using Map = CGAL::Pointer_property_map<K::Point_2>::const_type;
  CGAL::spatial_sort(order.begin(), order.end(),
                     CGAL::Spatial_sort_traits_adapter_2<K, Map>(CGAL::make_property_map(std::as_const(xy))));

  Dt dt;
  std::vector<DuplicatePair> duplicates;
  Dt::Face_handle hint;
  const std::size_t tick = std::max<std::size_t>(n / 100, 1);
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t i = order[k];
    const Dt::Vertex_handle v = dt.insert(xy[i], hint);
    if (v->info().id == kNone)
      v->info().id = static_cast<Index>(i);
    else
      duplicates.push_back({i, static_cast<std::size_t>(v->info().id)});
    hint = v->face();
    if (progress && k % tick == 0) progress(0.95 * static_cast<double>(k) / static_cast<double>(n));
  }
  std::vector<K::Point_2>().swap(xy);
  std::vector<std::size_t>().swap(order);
  if (dt.dimension() < 2) {
    if (dt.number_of_vertices() < 3)
      throw Error("need at least 3 distinct points to triangulate, got " +
                  std::to_string(dt.number_of_vertices()) + " (after merging " +
                  std::to_string(duplicates.size()) + " duplicates)");
    throw Error("all " + std::to_string(dt.number_of_vertices()) +
                " distinct points are collinear in XY: no triangle can be formed");
  }

  TriangulateResult result;
  result.input_points = n;
  result.seconds_insert = seconds_since(t0);
  const auto t1 = std::chrono::steady_clock::now();

  MergeResult merged = merge_duplicates(std::move(points), std::move(duplicates), options.duplicates);
  result.duplicates_merged = merged.merged;
  Tin& tin = result.tin;
  tin.vertices = std::move(merged.points);

  // Renumber CGAL's vertices once (n lookups in input order) rather than once per face corner (6n).
  if (!merged.vertex_of_input.empty())
    for (auto v = dt.finite_vertices_begin(); v != dt.finite_vertices_end(); ++v)
      v->info().id = merged.vertex_of_input[v->info().id];
  Index nf = 0;
  for (auto f = dt.finite_faces_begin(); f != dt.finite_faces_end(); ++f) f->info().id = nf++;
  tin.triangles.resize(nf);
  tin.neighbours.resize(nf);
  for (auto f = dt.finite_faces_begin(); f != dt.finite_faces_end(); ++f) {
    Triangle& tri = tin.triangles[f->info().id];
    Triangle& nb = tin.neighbours[f->info().id];
    for (int i = 0; i < 3; ++i) {
      tri[i] = f->vertex(i)->info().id;
      const Dt::Face_handle g = f->neighbor(i);
      nb[i] = dt.is_infinite(g) ? kNone : g->info().id;
    }
  }
  result.vertex_of_input = std::move(merged.vertex_of_input);
  result.seconds_convert = seconds_since(t1);
  if (progress) progress(1.0);
  return result;
}

}  // namespace tinopt
