// The lines' arrangement, built in a constrained triangulation of the lines alone (the kernel and the
// crossings as in constrained.cpp: the exact crossing rounded to a double; tests check that the points
// around a crossing do not change its bits).
#include "triangulate/line_arrangement.h"

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Constrained_triangulation_plus_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <unordered_map>
#include <utility>

#include "core/error.h"
#include "triangulate/cgal_points.h"

namespace tinopt {
namespace {

using cgal_points::Id;
using cgal_points::K;
using Vb = CGAL::Triangulation_vertex_base_with_info_2<Id, K>;
using Fb = CGAL::Constrained_triangulation_face_base_2<K>;
using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
using Cdtp = CGAL::Constrained_triangulation_plus_2<CGAL::Constrained_Delaunay_triangulation_2<K, Tds, CGAL::Exact_predicates_tag>>;
using Vertex = Cdtp::Vertex_handle;

struct Segment {
  Cdtp::Constraint_id cid;
  Vertex a, b;
  std::uint32_t line;
  bool ring, has_z;
};

class Arranger {
 public:
  Arranger(const Constraints& c, double max_edge, LineArrangement& out) : c_(c), max_edge_(max_edge), a_(out) {}

  void run() {
    std::size_t points = 0;
    for (const auto* set : {&c_.breaklines, &c_.boundary})
      for (const ConstraintLine& l : *set) {
        if (l.points.size() < 2)
          throw Error(l.where + ": a line needs at least 2 points, it has " + std::to_string(l.points.size()));
        points += l.points.size();
      }
    line_points_ = static_cast<std::int64_t>(points);
    a_.breaklines = c_.breaklines.size();
    a_.lines = c_.breaklines.size() + c_.boundary.size();
    std::uint32_t line = 0;
    for (const auto* set : {&c_.breaklines, &c_.boundary})
      for (const ConstraintLine& l : *set) add_line(l, set == &c_.boundary, line++);
    crossings();
  }

 private:
  // The vertex at p's XY, made when none is there yet (CGAL finds an existing one: XY equality, -0 == 0).
  Vertex vertex_at(double x, double y, double z, LineArrangement::Kind kind, std::int64_t number, bool* made) {
    const Vertex v = t_.insert(K::Point_2(x, y), last_ == Vertex{} ? Cdtp::Face_handle{} : last_->face());
    last_ = v;
    *made = v->info().id == kNone;
    if (*made) {
      v->info().id = static_cast<Index>(a_.vertices.size());
      a_.vertices.push_back({x, y, z});
      a_.number.push_back(number);
      a_.kind.push_back(kind);
      a_.sets_z.push_back(kind == LineArrangement::kPoint3d);
      a_.z_spread.push_back(0);
    }
    return v;
  }

  void add_line(const ConstraintLine& l, bool ring, std::uint32_t line) {
    std::vector<Vertex> vs;
    const std::size_t n = l.points.size(), segments = ring ? n : n - 1;
    for (std::size_t i = 0; i < segments + 1; ++i) {
      const std::size_t j = i % n;
      if (i > 0) split(l.points[i - 1], l.points[j], vs);
      if (i == n) break;
      const Vec3& p = l.points[i];
      bool made = false;
      const Vertex v = vertex_at(p.x, p.y, p.z, l.has_z ? LineArrangement::kPoint3d : LineArrangement::kPoint2d,
                                 static_cast<std::int64_t>(a_.line_vertex.size()), &made);
      if (!made && l.has_z) {  // the surveyed line wins over what was there
        a_.vertices[v->info().id].z = p.z;
        a_.sets_z[v->info().id] = 1;
      }
      a_.line_vertex.push_back(v->info().id);
      a_.line_first.push_back(made);
      vs.push_back(v);
    }
    if (ring) vs.push_back(vs.front());
    for (std::size_t i = 0; i + 1 < vs.size(); ++i)
      if (vs[i] != vs[i + 1])  // a repeated point
        segments_.push_back({t_.insert_constraint(vs[i], vs[i + 1]), vs[i], vs[i + 1], line, ring, l.has_z});
  }

  // With max_edge, a segment longer than it gets evenly spaced vertices (z linear along it): the triangles
  // beside a long constrained edge would have long free edges, and trimming them would cut the line away.
  void split(const Vec3& a, const Vec3& b, std::vector<Vertex>& vs) {
    if (!(max_edge_ > 0)) return;
    const double pieces = std::ceil(std::hypot(b.x - a.x, b.y - a.y) / max_edge_);
    for (double k = 1; k < pieces; ++k) {
      const double f = k / pieces;
      ++split_positions_;
      bool made = false;
      vs.push_back(vertex_at(a.x + f * (b.x - a.x), a.y + f * (b.y - a.y), a.z + f * (b.z - a.z),
                             LineArrangement::kSplit, line_points_ + split_positions_ - 1, &made));
    }
  }

  // The vertices CGAL made where lines cross, their z, and the pieces between consecutive vertices.
  void crossings() {
    const auto first = static_cast<Index>(a_.vertices.size());
    std::int64_t next = line_points_ + split_positions_;
    std::unordered_map<Index, std::array<double, 4>> acc[2];  // [has_z]: sum, count, min, max of the lines' z
    for (const Segment& s : segments_) {
      const Vec3 pa = a_.vertices[s.a->info().id], pb = a_.vertices[s.b->info().id];
      const double len = std::hypot(pb.x - pa.x, pb.y - pa.y);
      Index prev = kNone;
      for (Vertex v : t_.vertices_in_constraint(s.cid)) {
        if (v->info().id == kNone) {
          v->info().id = static_cast<Index>(a_.vertices.size());
          a_.vertices.push_back({v->point().x(), v->point().y(), 0});
          a_.number.push_back(next++);
          a_.kind.push_back(LineArrangement::kCrossing);
          a_.sets_z.push_back(0);
          a_.z_spread.push_back(0);
        }
        const Index id = v->info().id;
        if (prev != kNone) a_.pieces.push_back({prev, id, s.line, s.ring, s.has_z});
        prev = id;
        if (id < first) continue;  // a line point: it has its height
        const Vec3& p = a_.vertices[id];
        const double z = pa.z + (len > 0 ? std::hypot(p.x - pa.x, p.y - pa.y) / len : 0) * (pb.z - pa.z);
        auto [it, fresh] = acc[s.has_z].try_emplace(id, std::array<double, 4>{0, 0, z, z});
        std::array<double, 4>& q = it->second;
        q[0] += z, q[1] += 1, q[2] = std::min(q[2], z), q[3] = std::max(q[3], z);
      }
    }
    for (int has_z : {0, 1})
      for (const auto& [id, q] : acc[has_z]) {
        if (!has_z && acc[1].count(id)) continue;
        a_.vertices[id].z = q[0] / q[1];
        a_.z_spread[id] = q[3] - q[2];
      }
  }

  const Constraints& c_;
  const double max_edge_;
  LineArrangement& a_;
  Cdtp t_;
  std::vector<Segment> segments_;
  std::int64_t line_points_ = 0, split_positions_ = 0;
  Vertex last_{};  // the last vertex made or found: the start of the next search
};

}  // namespace

LineArrangement arrange_lines(const Constraints& c, double max_edge) {
  LineArrangement a;
  Arranger(c, max_edge, a).run();
  a.points_at.assign(a.vertices.size(), 0);
  a.made.assign(a.vertices.size(), 0);
  for (std::size_t r = 0; r < a.line_vertex.size(); ++r) {
    ++a.points_at[a.line_vertex[r]];
    a.made[a.line_vertex[r]] |= a.line_first[r];
  }
  return a;
}

}  // namespace tinopt
