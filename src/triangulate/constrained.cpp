// The constrained Delaunay TIN (CGAL Constrained_triangulation_plus_2): breaklines and boundary rings as
// constraints, the TIN clipped to the rings. Without constraints, triangulate() of delaunay.cpp.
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
class Builder {
 public:
  Builder(std::vector<Vec3>& points, const Constraints& c, const TriangulateOptions& o, TriangulateResult& r)
      : points_(points), c_(c), o_(o), r_(r) {}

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
    // Heights of the 2D lines from the (merged) points alone, before any constraint changes the triangulation.
    std::vector<std::vector<double>> z_lines = line_heights(c_.breaklines), z_rings = line_heights(c_.boundary);

    for (std::size_t k = 0; k < c_.breaklines.size(); ++k) insert_line(c_.breaklines[k], z_lines[k], false, k);
    for (std::size_t k = 0; k < c_.boundary.size(); ++k) insert_line(c_.boundary[k], z_rings[k], true, k);
    if (progress) progress(0.9);
    interpolate_crossings();
    r_.input_points = n;
    r_.seconds_insert = seconds_since(t0);
    const auto t1 = std::chrono::steady_clock::now();
    convert();
    r_.seconds_convert = seconds_since(t1);
  }

 private:
  std::vector<std::vector<double>> line_heights(const std::vector<ConstraintLine>& lines) {
    std::vector<std::vector<double>> z(lines.size());
    for (std::size_t k = 0; k < lines.size(); ++k) {
      const ConstraintLine& l = lines[k];
      if (l.points.size() < 2) throw Error(l.where + ": a line needs at least 2 points, it has " + std::to_string(l.points.size()));
      for (std::size_t i = 0; i < l.points.size(); ++i) {
        if (l.has_z) {
          z[k].push_back(l.points[i].z);
          continue;
        }
        if (c_.draped) {
          z[k].push_back(l.points[i].z);
          continue;
        }
        const double h = drape(t_, vertices_, l.points[i].x, l.points[i].y);
        if (std::isnan(h))
          throw Error(l.where + ": point " + std::to_string(i + 1) +
                      " lies outside the points, so a 2D line has no height there (give it z, or keep it inside)");
        z[k].push_back(h);
      }
    }
    return z;
  }

  Vertex vertex_at(const Vec3& p, double z, bool has_z) {
    // A face kept as hint may be gone after a constraint went in; a vertex stays, so ask it for one.
    const Vertex v = t_.insert(K::Point_2(p.x, p.y), last_ == Vertex{} ? Cdtp::Face_handle{} : last_->face());
    last_ = v;
    const bool added = v->info().id == kNone;
    r_.line_point_added.push_back(added);
    if (added) {
      v->info().id = static_cast<Index>(vertices_.size());
      vertices_.push_back({p.x, p.y, z});
      number_.push_back(static_cast<std::int64_t>(r_.line_points));
      ++r_.constraint_vertices;
      if (!has_z) ++r_.draped_vertices;
    } else {
      ++r_.constraint_on_points;
      if (has_z) vertices_[v->info().id].z = z;  // the surveyed line wins over the point it lands on
    }
    ++r_.line_points;
    return v;
  }

  void insert_line(const ConstraintLine& l, const std::vector<double>& z, bool ring, std::size_t line) {
    std::vector<Vertex> vs;
    const std::size_t n = l.points.size(), segments = ring ? n : n - 1;
    for (std::size_t i = 0; i < segments + 1; ++i) {
      const std::size_t j = i % n;
      if (i > 0) split_segment(l.points[i - 1], z[i - 1], l.points[j], z[j], vs);
      if (i < n) vs.push_back(vertex_at(l.points[i], z[i], l.has_z));
    }
    if (ring) vs.push_back(vs.front());
    for (std::size_t i = 0; i + 1 < vs.size(); ++i) {
      const Vertex a = vs[i], b = vs[i + 1];
      if (a == b) continue;  // repeated point
      segments_.push_back({t_.insert_constraint(a, b), a, b, ring, l.has_z, line});
    }
  }

  // With max_edge, a segment longer than it gets evenly spaced vertices (z linear along it): the triangles
  // beside a long constrained edge would have long free edges, and trimming them would cut the line away.
  void split_segment(const Vec3& a, double za, const Vec3& b, double zb, std::vector<Vertex>& vs) {
    if (!(o_.max_edge > 0)) return;
    const double pieces = std::ceil(std::hypot(b.x - a.x, b.y - a.y) / o_.max_edge);
    for (double k = 1; k < pieces; ++k) {
      const double f = k / pieces;
      const Vertex v = t_.insert(K::Point_2(a.x + f * (b.x - a.x), a.y + f * (b.y - a.y)), last_->face());
      last_ = v;
      ++split_positions_;
      if (v->info().id == kNone) {
        v->info().id = static_cast<Index>(vertices_.size());
        vertices_.push_back({v->point().x(), v->point().y(), za + f * (zb - za)});
        number_.push_back(-static_cast<std::int64_t>(split_positions_));  // numbered once the line points are counted
        ++r_.constraint_vertices;
        ++r_.split_vertices;
      }
      vs.push_back(v);
    }
  }

  // Vertices CGAL created where constraints cross: z linear along each segment through it, the mean over
  // the 3D lines through it (draped 2D lines only where no 3D line passes: surveyed heights win).
  void interpolate_crossings() {
    const Index first = static_cast<Index>(vertices_.size());
    // Split vertices after the line points, crossings after both.
    const auto lines = static_cast<std::int64_t>(r_.line_points);
    for (std::int64_t& k : number_)
      if (k < 0) k = lines - k - 1;
    std::int64_t crossing = lines + static_cast<std::int64_t>(split_positions_);
    std::unordered_map<Index, std::array<double, 4>> acc[2];  // [has_z]: sum, count, min, max of the lines' z
    for (const Segment& s : segments_) {
      const Vec3 a = vertices_[s.a->info().id], b = vertices_[s.b->info().id];
      const double len = std::hypot(b.x - a.x, b.y - a.y);
      for (Vertex v : t_.vertices_in_constraint(s.cid)) {
        if (v->info().id == kNone) {
          v->info().id = static_cast<Index>(vertices_.size());
          vertices_.push_back({v->point().x(), v->point().y(), 0});
          number_.push_back(crossing++);
          ++r_.intersection_vertices;
        }
        if (v->info().id < first) continue;  // a point of the data or of a line: it has its height
        const Vec3& p = vertices_[v->info().id];
        const double z = a.z + (len > 0 ? std::hypot(p.x - a.x, p.y - a.y) / len : 0) * (b.z - a.z);
        auto [it, fresh] = acc[s.has_z].try_emplace(v->info().id, std::array<double, 4>{0, 0, z, z});
        std::array<double, 4>& q = it->second;
        q[0] += z, q[1] += 1, q[2] = std::min(q[2], z), q[3] = std::max(q[3], z);
      }
    }
    for (int has_z : {0, 1})
      for (const auto& [id, q] : acc[has_z]) {
        if (!has_z && acc[1].count(id)) continue;
        vertices_[id].z = q[0] / q[1];
        r_.intersection_z_spread = std::max(r_.intersection_z_spread, q[3] - q[2]);
      }
  }

  // Faces inside the rings by the even-odd rule: a flood fill from outside that changes side across every
  // ring segment (twice across an edge two rings share).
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
    side[t_.infinite_face()->info().id] = 0;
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
    const bool clip = !c_.boundary.empty();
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
    if (faces.empty()) throw Error("the boundary encloses none of the points' triangles: the TIN would be empty");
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
      for (Vertex v : t_.vertices_in_constraint(s.cid)) {
        const Index id = new_id[v->info().id];
        if (id == kNone) flush();
        else if (chain.empty() || chain.back() != id) chain.push_back(id);
      }
    }
    flush();
  }

  struct Segment {
    Cdtp::Constraint_id cid;
    Vertex a, b;
    bool ring, has_z;
    std::size_t line;  // index into breaklines or boundary
  };

  std::vector<Vec3>& points_;
  const Constraints& c_;
  const TriangulateOptions& o_;
  TriangulateResult& r_;
  Cdtp t_;
  std::vector<Vec3> vertices_;  // merged data points, then constraint vertices, then crossings
  std::vector<std::int64_t> number_;  // of each constraint vertex (vertices_ from data_vertices_ on)
  std::size_t split_positions_ = 0;
  std::vector<std::int32_t> vertex_of_input_;
  std::size_t data_vertices_ = 0;
  std::vector<Segment> segments_;
  Vertex last_{};  // the last vertex a line point gave: the start of the next one's search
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

TriangulateResult triangulate(std::vector<Vec3> points, const Constraints& constraints,
                              const TriangulateOptions& options, const ProgressFn& progress) {
  TriangulateResult r;
  if (constraints.empty()) {
    r = triangulate(std::move(points), options, progress);
  } else {
    cgal_points::check_count(points.size());
    Builder(points, constraints, options, r).run(progress);
    if (progress) progress(1.0);
  }
  const TrimResult trim = trim_long_triangles(r.tin, options.trim_long ? options.max_edge : 0, &r.constrained_edges);
  r.max_edge_removed = trim.removed;
  r.max_edge_kept = trim.kept;
  r.slivers_removed = trim_hull_slivers(r.tin, options.sliver_ratio, &r.constrained_edges);
  return r;
}

}  // namespace tinopt
