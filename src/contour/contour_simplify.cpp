#include "contour/contour_simplify.h"

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Constrained_triangulation_plus_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polyline_simplification_2/Squared_distance_cost.h>
#include <CGAL/Polyline_simplification_2/Stop_above_cost_threshold.h>
#include <CGAL/Polyline_simplification_2/simplify.h>

namespace tinopt {
namespace {

namespace PS = CGAL::Polyline_simplification_2;
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Vb = PS::Vertex_base_2<K>;
using Fb = CGAL::Constrained_triangulation_face_base_2<K>;
using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
using Cdt = CGAL::Constrained_Delaunay_triangulation_2<K, Tds, CGAL::Exact_predicates_tag>;
using Ct = CGAL::Constrained_triangulation_plus_2<Cdt>;
using Point = K::Point_2;

}  // namespace

std::vector<ContourLine> simplify_contours(std::vector<ContourLine> lines, double tolerance) {
  if (!(tolerance > 0) || lines.empty()) return lines;
  Ct ct;
  {
    // All points first, spatially sorted: then the constraints mostly find their vertices and edges in place.
    std::vector<Point> all;
    for (const ContourLine& line : lines)
      for (const Vec3& p : line.points) all.emplace_back(p.x, p.y);
    ct.insert(all.begin(), all.end());
  }
  std::vector<Ct::Constraint_id> ids;
  ids.reserve(lines.size());
  std::vector<Point> pts;
  for (const ContourLine& line : lines) {
    pts.clear();
    const std::size_t n = line.points.size() - (line.closed ? 1 : 0);  // a closed ring without its closing point
    for (std::size_t i = 0; i < n; ++i) pts.emplace_back(line.points[i].x, line.points[i].y);
    const Ct::Constraint_id cid = ct.insert_constraint(pts.begin(), pts.end(), line.closed);
    ids.push_back(cid);
    if (line.closed) {
      // The simplifier keeps only a ring's first vertex; three fixed vertices keep it a ring.
      std::size_t i = 0, m = 0;
      for (auto it = ct.vertices_in_constraint_begin(cid); it != ct.vertices_in_constraint_end(cid); ++it) ++m;
      for (auto it = ct.vertices_in_constraint_begin(cid); it != ct.vertices_in_constraint_end(cid); ++it, ++i)
        if (i == 0 || i == m / 3 || i == 2 * m / 3) (*it)->set_removable(false);
    }
  }
  PS::simplify(ct, PS::Squared_distance_cost(), PS::Stop_above_cost_threshold(tolerance * tolerance));
  for (std::size_t l = 0; l < lines.size(); ++l) {
    ContourLine& line = lines[l];
    std::vector<Vec3> out;
    for (auto it = ct.vertices_in_constraint_begin(ids[l]); it != ct.vertices_in_constraint_end(ids[l]); ++it) {
      const Point& p = (*it)->point();
      const Vec3 v{p.x(), p.y(), line.level};
      if (out.empty() || !(out.back() == v)) out.push_back(v);
    }
    if (line.closed && !out.empty() && !(out.front() == out.back())) out.push_back(out.front());
    line.points.swap(out);
  }
  return lines;
}

}  // namespace tinopt
