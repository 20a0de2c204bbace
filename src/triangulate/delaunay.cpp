// The Delaunay TIN of the points alone (the fast path); constrained.cpp has the one with constraints.
#include "triangulate/delaunay.h"

#include <CGAL/Delaunay_triangulation_2.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <chrono>
#include <utility>

#include "core/error.h"
#include "triangulate/cgal_points.h"

namespace tinopt {
namespace {

using cgal_points::Id;
using cgal_points::K;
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
  cgal_points::check_count(n);
  const auto t0 = std::chrono::steady_clock::now();

  Dt dt;
  std::vector<DuplicatePair> duplicates = cgal_points::insert_points(dt, points, progress, 0.95);
  cgal_points::check_dimension(dt, duplicates.size());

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
