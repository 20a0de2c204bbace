// The constrained Delaunay TIN (CGAL Constrained_triangulation_plus_2): the lines arranged first
// (line_arrangement.cpp, where they cross), their vertices and pieces inserted among the points, the TIN
// clipped to the rings. Without constraints, triangulate() of delaunay.cpp.
//
// Kernel and intersections: Exact_predicates_inexact_constructions_kernel with Exact_predicates_tag. Every
// predicate is exact; where two constraints cross, CGAL computes the intersection point in doubles and, when
// that point falls outside the two triangles beside the crossing, again with the exact kernel, rounded. The
// TIN stores doubles, so this gives the exact crossing rounded to a double, and a triangulation that is valid
// (every triangle strictly counter-clockwise) for the doubles it holds; exact rational vertices
// (Exact_intersections_tag with an exact-constructions kernel) would lose that when rounded on the way out.
#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Constrained_triangulation_plus_2.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <unordered_map>
#include <utility>

#include "core/error.h"
#include "core/predicates.h"
#include "triangulate/cgal_points.h"
#include "triangulate/delaunay.h"
#include "triangulate/line_arrangement.h"
#include "triangulate/trim.h"

namespace tinopt {
namespace {

using cgal_points::Id;
using cgal_points::K;
using Vb = CGAL::Triangulation_vertex_base_with_info_2<Id, K>;
using Fb = CGAL::Constrained_triangulation_face_base_2<K, CGAL::Triangulation_face_base_with_info_2<Id, K>>;
using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
using Cdt = CGAL::Constrained_Delaunay_triangulation_2<K, Tds, CGAL::Exact_predicates_tag>;
using Cdtp = CGAL::Constrained_triangulation_plus_2<Cdt>;
using Vertex = Cdtp::Vertex_handle;

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

std::uint64_t pair_key(Index a, Index b) {
  if (a > b) std::swap(a, b);
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(a)) << 32) | static_cast<std::uint32_t>(b);
}

// The z of (x, y) on the triangulation of the points, or NaN outside it.
double drape(const Cdtp& t, const std::vector<Vec3>& points, double x, double y) {
  const Cdtp::Face_handle f = t.locate(K::Point_2(x, y));
  if (t.is_infinite(f)) return std::nan("");
  return height_on({points[f->vertex(0)->info().id], points[f->vertex(1)->info().id], points[f->vertex(2)->info().id]},
                   x, y);
}

// Builds the constrained triangulation and converts it; the points keep their input numbering until merged.
// The lines come arranged (line_arrangement.h), or as Constraints, draped here and arranged.
class Builder {
 public:
  Builder(std::vector<Vec3>& points, const Constraints* c, const LineArrangement* a, const TriangulateOptions& o,
          TriangulateResult& r)
      : points_(points), c_(c), a_(a), o_(o), r_(r) {}

  void run(const ProgressFn& progress) {
    const auto t0 = std::chrono::steady_clock::now();
    std::vector<DuplicatePair> duplicates = cgal_points::insert_points(t_, points_, progress, 0.8);
    cgal_points::check_dimension(t_, duplicates.size());
    const std::size_t n = points_.size();
    MergeResult merged = merge_duplicates(std::move(points_), std::move(duplicates), o_.duplicates);
    r_.duplicates_merged = merged.merged;
    vertices_ = std::move(merged.points);
    if (!merged.vertex_of_input.empty())
      for (auto v = t_.finite_vertices_begin(); v != t_.finite_vertices_end(); ++v)
        v->info().id = merged.vertex_of_input[v->info().id];
    vertex_of_input_ = std::move(merged.vertex_of_input);
    data_vertices_ = vertices_.size();
    if (a_ == nullptr) {
      // Heights of the 2D lines from the (merged) points alone, before any constraint changes the triangulation.
      Constraints lines = *c_;
      drape_lines(lines.breaklines);
      drape_lines(lines.boundary);
      own_ = arrange_lines(lines, o_.max_edge);
      a_ = &own_;
    }
    insert_lines();
    if (progress) progress(0.9);
    r_.input_points = n;
    r_.seconds_insert = seconds_since(t0);
    const auto t1 = std::chrono::steady_clock::now();
    convert();
    r_.seconds_convert = seconds_since(t1);
  }

 private:
  void drape_lines(std::vector<ConstraintLine>& lines) {
    if (c_->draped) return;
    for (ConstraintLine& l : lines) {
      if (l.has_z) continue;
      for (std::size_t i = 0; i < l.points.size(); ++i) {
        const double h = drape(t_, vertices_, l.points[i].x, l.points[i].y);
        if (std::isnan(h))
          throw Error(l.where + ": point " + std::to_string(i + 1) +
                      " lies outside the points, so a 2D line has no height there (give it z, or keep it inside)");
        l.points[i].z = h;
      }
    }
  }

  // The vertices (a 3D line's z replaces a data point's at its XY), then the pieces.
  void insert_lines() {
    const LineArrangement& a = *a_;
    std::vector<Vertex> handle(a.vertices.size());
    r_.line_vertex_added.assign(a.vertices.size(), 0);
    Vertex last{};  // the last vertex: the start of the next search (a face kept as hint may be gone)
    for (std::size_t k = 0; k < a.vertices.size(); ++k) {
      const Vec3& p = a.vertices[k];
      const Vertex v = t_.insert(K::Point_2(p.x, p.y), last == Vertex{} ? Cdtp::Face_handle{} : last->face());
      last = handle[k] = v;
      if (v->info().id == kNone) {
        v->info().id = static_cast<Index>(vertices_.size());
        vertices_.push_back(p);
        number_.push_back(a.number[k]);
        r_.line_vertex_added[k] = 1;
        if (a.kind[k] == LineArrangement::kSplit) ++r_.constraint_vertices, ++r_.split_vertices;
        if (a.kind[k] == LineArrangement::kCrossing) {
          ++r_.intersection_vertices;
          r_.intersection_z_spread = std::max(r_.intersection_z_spread, a.z_spread[k]);
        }
      } else if (a.sets_z[k]) {
        vertices_[v->info().id].z = p.z;  // the surveyed line wins over the point it lands on
      }
    }
    // Of the line points at a vertex, the one that made it counts as inserted when the vertex is new.
    for (std::size_t k = 0; k < a.vertices.size(); ++k) {
      r_.line_points += a.points_at[k];
      const bool inserted = a.made[k] && r_.line_vertex_added[k];
      r_.constraint_vertices += inserted;
      r_.draped_vertices += inserted && a.kind[k] == LineArrangement::kPoint2d;
      r_.constraint_on_points += a.points_at[k] - inserted;
    }
    for (const LineArrangement::Piece& p : a.pieces)
      segments_.push_back({t_.insert_constraint(handle[p.a], handle[p.b]), p.ring, p.line});
    // No two pieces cross (they are edges of one triangulation): CGAL made no vertex of its own.
    for (auto v = t_.finite_vertices_begin(); v != t_.finite_vertices_end(); ++v)
      if (v->info().id == kNone)
        throw Error("the lines' pieces cross at (" + std::to_string(v->point().x()) + ", " +
                    std::to_string(v->point().y()) + ") although they were arranged: an internal error");
  }

  // Faces inside the rings by the even-odd rule: a flood fill from outside that changes side across every
  // ring segment (twice across an edge two rings share). Outside is inside when rings left out enclose it.
  std::vector<char> inside_faces() {
    std::unordered_map<std::uint64_t, int> ring_edges;
    for (const Segment& s : segments_) {
      if (!s.ring) continue;
      Vertex prev{};
      for (Vertex v : t_.vertices_in_constraint(s.cid)) {
        if (prev != Vertex{}) ++ring_edges[pair_key(prev->info().id, v->info().id)];
        prev = v;
      }
    }
    Index nf = 0;
    for (auto f = t_.all_faces_begin(); f != t_.all_faces_end(); ++f) f->info().id = nf++;
    std::vector<char> side(static_cast<std::size_t>(nf), -1);
    std::vector<Cdtp::Face_handle> stack{t_.infinite_face()};
    side[t_.infinite_face()->info().id] = a_->beyond_inside;
    while (!stack.empty()) {
      const Cdtp::Face_handle f = stack.back();
      stack.pop_back();
      for (int i = 0; i < 3; ++i) {
        const Cdtp::Face_handle g = f->neighbor(i);
        if (side[g->info().id] >= 0) continue;
        int flips = 0;
        if (f->is_constrained(i) && !t_.is_infinite(f->vertex(t_.cw(i))) && !t_.is_infinite(f->vertex(t_.ccw(i)))) {
          const auto it = ring_edges.find(pair_key(f->vertex(t_.cw(i))->info().id, f->vertex(t_.ccw(i))->info().id));
          if (it != ring_edges.end()) flips = it->second;
        }
        side[g->info().id] = static_cast<char>(side[f->info().id] ^ (flips & 1));
        stack.push_back(g);
      }
    }
    return side;
  }

  void convert() {
    std::vector<char> side;
    const bool clip = a_->lines > a_->breaklines;  // rings: a tile inserts those near it whole
    if (clip) side = inside_faces();
    std::vector<Cdtp::Face_handle> faces;
    for (auto f = t_.finite_faces_begin(); f != t_.finite_faces_end(); ++f)
      if (!clip || side[f->info().id] == 1) faces.push_back(f);
    for (auto f = t_.all_faces_begin(); f != t_.all_faces_end(); ++f) f->info().id = kNone;
    // Vertices of kept faces only: points outside the rings are dropped.
    std::vector<Index> new_id(vertices_.size(), kNone);
    for (std::size_t k = 0; k < faces.size(); ++k) {
      faces[k]->info().id = static_cast<Index>(k);
      for (int i = 0; i < 3; ++i) new_id[faces[k]->vertex(i)->info().id] = 0;
    }
    Tin& tin = r_.tin;
    for (std::size_t v = 0; v < vertices_.size(); ++v)
      if (new_id[v] == 0) {
        new_id[v] = static_cast<Index>(tin.vertices.size());
        tin.vertices.push_back(vertices_[v]);
        r_.constraint_vertex_number.push_back(v < data_vertices_ ? -1 : number_[v - data_vertices_]);
      }
    if (faces.empty() && !a_->part) throw Error("the boundary encloses none of the points' triangles: the TIN would be empty");
    tin.triangles.resize(faces.size());
    tin.neighbours.resize(faces.size());
    for (std::size_t k = 0; k < faces.size(); ++k) {
      const Cdtp::Face_handle f = faces[k];
      const Index id = static_cast<Index>(k);
      for (int i = 0; i < 3; ++i) {
        tin.triangles[k][i] = new_id[f->vertex(i)->info().id];
        const Index n = f->neighbor(i)->info().id;  // kNone for infinite and clipped faces
        tin.neighbours[k][i] = n;
        if (f->is_constrained(i) && (n == kNone || n > id)) {
          const Index a = new_id[f->vertex(t_.cw(i))->info().id], b = new_id[f->vertex(t_.ccw(i))->info().id];
          r_.constrained_edges.push_back({std::min(a, b), std::max(a, b)});
        }
      }
    }
    // The input points' vertices, renumbered; those outside the rings dropped.
    const std::size_t n = r_.input_points;
    std::vector<std::int32_t> of_input(n);
    for (std::size_t i = 0; i < n; ++i) {
      of_input[i] = new_id[vertex_of_input_.empty() ? i : static_cast<std::size_t>(vertex_of_input_[i])];
      r_.points_outside += of_input[i] == kNone;
    }
    breakline_chains(new_id);
    const bool identity = r_.points_outside == 0 && r_.duplicates_merged == 0 && r_.tin.vertices.size() == n;
    if (!identity) r_.vertex_of_input = std::move(of_input);
  }

  // Each breakline as the chain of TIN vertices along it (segments_ hold the lines in order), split where
  // it leaves the boundary.
  void breakline_chains(const std::vector<Index>& new_id) {
    std::vector<Index> chain;
    std::size_t line = 0;
    auto flush = [&] {
      if (chain.size() >= 2) r_.breakline_vertices.push_back(chain), r_.breakline_chain_lines.push_back(line);
      chain.clear();
    };
    for (const Segment& s : segments_) {
      if (s.ring) continue;
      if (s.line != line) flush(), line = s.line;
      bool start = true;
      for (Vertex v : t_.vertices_in_constraint(s.cid)) {
        const Index id = new_id[v->info().id];
        if (start && !chain.empty() && chain.back() != id) flush();  // a piece this TIN lacks (tiles)
        start = false;
        if (id == kNone) flush();
        else if (chain.empty() || chain.back() != id) chain.push_back(id);
      }
    }
    flush();
  }

  struct Segment {
    Cdtp::Constraint_id cid;
    bool ring;
    std::size_t line;  // index over the breaklines, then the rings
  };

  std::vector<Vec3>& points_;
  const Constraints* c_;
  const LineArrangement* a_;  // given, or own_
  LineArrangement own_;        // the arrangement of Constraints given as such
  const TriangulateOptions& o_;
  TriangulateResult& r_;
  Cdtp t_;
  std::vector<Vec3> vertices_;  // merged data points, then the lines' vertices
  std::vector<std::int64_t> number_;  // of each line vertex (vertices_ from data_vertices_ on)
  std::vector<std::int32_t> vertex_of_input_;
  std::size_t data_vertices_ = 0;
  std::vector<Segment> segments_;  // the pieces inserted, in the arrangement's order
};

}  // namespace

double height_on(std::array<Vec3, 3> c, double x, double y) {
  std::sort(c.begin(), c.end(), [](const Vec3& a, const Vec3& b) { return a.x != b.x ? a.x < b.x : a.y < b.y; });
  const Vec3 q{x, y, 0};
  // On a corner or an edge, from that corner or edge alone: a neighbouring triangle gives the same bits.
  for (int i = 0; i < 3; ++i)
    if (c[i].x == x && c[i].y == y) return c[i].z;
  for (int i = 0; i < 3; ++i)
    for (int j = i + 1; j < 3; ++j) {
      const Vec3 &a = c[i], &b = c[j];
      if (orient2d(a, b, q) != 0) continue;
      const double dx = b.x - a.x, dy = b.y - a.y;
      const double f = ((x - a.x) * dx + (y - a.y) * dy) / (dx * dx + dy * dy);
      if (f >= 0 && f <= 1) return a.z + f * (b.z - a.z);
    }
  const double d = (c[1].x - c[0].x) * (c[2].y - c[0].y) - (c[2].x - c[0].x) * (c[1].y - c[0].y);
  const double l1 = ((x - c[0].x) * (c[2].y - c[0].y) - (c[2].x - c[0].x) * (y - c[0].y)) / d;
  const double l2 = ((c[1].x - c[0].x) * (y - c[0].y) - (x - c[0].x) * (c[1].y - c[0].y)) / d;
  return c[0].z + l1 * (c[1].z - c[0].z) + l2 * (c[2].z - c[0].z);
}

std::vector<DrapeHit> drape_points(std::vector<Vec3> points, const std::vector<Vec3>& at, DuplicatePolicy duplicates) {
  Cdtp t;
  std::vector<DuplicatePair> pairs = cgal_points::insert_points(t, points, {}, 0);
  MergeResult merged = merge_duplicates(std::move(points), std::move(pairs), duplicates);
  points = std::move(merged.points);
  if (!merged.vertex_of_input.empty())
    for (auto v = t.finite_vertices_begin(); v != t.finite_vertices_end(); ++v)
      v->info().id = merged.vertex_of_input[v->info().id];
  std::vector<DrapeHit> hits(at.size());
  if (t.dimension() < 2) return hits;
  Cdtp::Face_handle hint;
  for (std::size_t k = 0; k < at.size(); ++k) {
    const Cdtp::Face_handle f = t.locate(K::Point_2(at[k].x, at[k].y), hint);
    hint = f;
    if (t.is_infinite(f)) continue;
    DrapeHit& h = hits[k];
    h.inside = true;
    for (int i = 0; i < 3; ++i) h.corners[i] = points[f->vertex(i)->info().id];
    h.z = height_on(h.corners, at[k].x, at[k].y);
  }
  return hits;
}

namespace {

// The lines as Constraints (c) or arranged (a), then trimmed.
TriangulateResult constrained(std::vector<Vec3> points, const Constraints* c, const LineArrangement* a,
                              const TriangulateOptions& options, const ProgressFn& progress) {
  TriangulateResult r;
  if (c ? c->empty() : a->empty()) {
    r = triangulate(std::move(points), options, progress);
  } else {
    cgal_points::check_count(points.size());
    Builder(points, c, a, options, r).run(progress);
    if (progress) progress(1.0);
  }
  const TrimResult trim = trim_long_triangles(r.tin, options.trim_long ? options.max_edge : 0, &r.constrained_edges);
  r.max_edge_removed = trim.removed;
  r.max_edge_kept = trim.kept;
  r.slivers_removed = trim_hull_slivers(r.tin, options.sliver_ratio, &r.constrained_edges);
  return r;
}

}  // namespace

TriangulateResult triangulate(std::vector<Vec3> points, const Constraints& constraints,
                              const TriangulateOptions& options, const ProgressFn& progress) {
  return constrained(std::move(points), &constraints, nullptr, options, progress);
}

TriangulateResult triangulate(std::vector<Vec3> points, const LineArrangement& lines, const TriangulateOptions& options,
                              const ProgressFn& progress) {
  return constrained(std::move(points), nullptr, &lines, options, progress);
}

}  // namespace tinopt
