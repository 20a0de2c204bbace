#include "core/validate.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <iterator>
#include <limits>

#include "core/fork_join.h"
#include "core/predicates.h"

namespace tinopt {
namespace {

constexpr std::size_t kMaxListed = 10;

// Problems in the order a pass meets them: the first kMaxListed and how many. A two-thread pass fills one
// per half; the first half's, then the second's, list exactly what one thread would have.
struct Problems {
  std::vector<std::string> listed;
  std::size_t count = 0;
  void add(const std::string& what) {
    if (listed.size() < kMaxListed) listed.push_back(what);
    ++count;
  }
};

// Vertex v is written by thread k only when it lies in k's half of the vertices: every per-vertex value
// is then built in triangle order by one thread, so its bits do not depend on the thread count.
struct VertexHalf {
  Index lo, hi;
  bool owns(Index v) const { return v >= lo && v < hi; }
};

class Checker {
 public:
  Checker(const Tin& tin, const ValidateOptions& o)
      : tin_(tin), opt_(o), split_(o.threads >= 2 && worth_two_threads(tin.triangles.size())) {}

  Validation run() {
    if (!check_indices()) return std::move(v_);
    check_neighbours();
    check_edges();
    if (v_.problem_count == 0) check_vertices_and_boundary();
    if (opt_.terrain) check_orientation();
    if (opt_.terrain && v_.problem_count == 0) check_plan_overlap();
    v_.ok = v_.problem_count == 0;
    return std::move(v_);
  }

 private:
  void problem(const std::string& what) {
    if (v_.problems.size() < kMaxListed) v_.problems.push_back(what);
    ++v_.problem_count;
  }
  void add(const Problems& p) {
    for (const std::string& what : p.listed)
      if (v_.problems.size() < kMaxListed) v_.problems.push_back(what);
    v_.problem_count += p.count;
  }
  // work(k, begin, end, problems) over half k of [0, n) (or all of it), then the problems in order.
  template <class W>
  void in_order(std::size_t n, W&& work) {
    Problems part[2];
    in_halves(split_, [&](int k) {
      const HalfRange r = half_of(n, k, split_);
      work(k, r.begin, r.end, part[k]);
    });
    add(part[0]);
    add(part[1]);
  }
  VertexHalf vertex_half(int k) const {
    const HalfRange r = half_of(tin_.vertices.size(), k, split_);
    return {static_cast<Index>(r.begin), static_cast<Index>(r.end)};
  }
  static std::string tri_name(std::size_t t) { return "triangle " + std::to_string(t); }

  bool check_indices() {
    const std::size_t nv = tin_.vertices.size();
    if (tin_.neighbours.size() != tin_.triangles.size()) {
      problem("neighbour table has " + std::to_string(tin_.neighbours.size()) + " rows for " +
              std::to_string(tin_.triangles.size()) + " triangles");
      v_.ok = false;
      return false;
    }
    // Each half stops at its first index out of range; the second half's findings count only when the
    // first half had none, as when one thread stops there.
    Problems part[2];
    bool bad[2] = {false, false};
    in_halves(split_, [&](int k) {
      const HalfRange r = half_of(tin_.triangles.size(), k, split_);
      for (std::size_t t = r.begin; t < r.end && !bad[k]; ++t) {
        const Triangle& tri = tin_.triangles[t];
        for (Index v : tri)
          if (v < 0 || static_cast<std::size_t>(v) >= nv) {
            part[k].add(tri_name(t) + " refers to vertex " + std::to_string(v) + " of " + std::to_string(nv));
            bad[k] = true;
            break;
          }
        if (!bad[k] && (tri[0] == tri[1] || tri[1] == tri[2] || tri[0] == tri[2]))
          part[k].add(tri_name(t) + " repeats a vertex");
      }
    });
    add(part[0]);
    if (!bad[0]) add(part[1]);
    if (bad[0] || bad[1]) {
      v_.ok = false;
      return false;
    }
    return true;
  }

  void check_neighbours() {
    const std::size_t nt = tin_.triangles.size();
    in_order(nt, [&](int, std::size_t lo, std::size_t hi, Problems& found) {
      for (std::size_t t = lo; t < hi; ++t)
        for (Index i = 0; i < 3; ++i) {
          const Index n = tin_.neighbours[t][i];
          if (n == kNone) continue;
          if (n < 0 || static_cast<std::size_t>(n) >= nt || static_cast<std::size_t>(n) == t) {
            found.add(tri_name(t) + " edge " + std::to_string(i) + " has invalid neighbour " + std::to_string(n));
            continue;
          }
          const Index j = neighbour_slot(tin_.neighbours[n], static_cast<Index>(t));
          if (j == kNone) {
            found.add(tri_name(t) + " names " + tri_name(n) + " as neighbour, but not the other way round");
            continue;
          }
          const Triangle &a = tin_.triangles[t], &b = tin_.triangles[n];
          if (a[next3(i)] != b[prev3(j)] || a[prev3(i)] != b[next3(j)])
            found.add(tri_name(t) + " and " + tri_name(n) +
                      " are neighbours but do not share that edge in opposite directions");
        }
    });
  }

  // Every directed half-edge once; a boundary half-edge has no reversed twin anywhere. The half-edges
  // a -> b are grouped by a (counting sort: an offset per vertex, then each b), so a twin is looked for
  // among the few edges leaving one vertex. Sorting 64-bit keys of all half-edges took three times as
  // long, with twice the memory. The grouping is done in two rounds, each for the edges leaving one half of
  // the vertices: half the lists at a time (6 bytes a triangle) at the peak of the merge's statistics.
  void check_edges() {
    const std::size_t nt = tin_.triangles.size(), nv = tin_.vertices.size();
    const std::size_t cut[3] = {0, nv / 2, nv};
    // The boundary findings of both rounds as (triangle, slot), so that they can be listed in triangle order.
    struct Found {
      std::vector<std::array<std::size_t, 2>> at;
      std::size_t count = 0;
    };
    std::vector<std::array<std::size_t, 2>> boundary_at[2];
    std::size_t boundary_problems = 0, boundary[2] = {0, 0};
    for (int round = 0; round < 2; ++round) {
      const std::size_t v0 = cut[round], v1 = cut[round + 1];
      auto mine = [&](Index v) { return static_cast<std::size_t>(v) >= v0 && static_cast<std::size_t>(v) < v1; };
      std::vector<std::size_t> first(v1 - v0 + 1, 0);
      for (const Triangle& tri : tin_.triangles)
        for (Index i = 0; i < 3; ++i)
          if (mine(tri[next3(i)])) ++first[static_cast<std::size_t>(tri[next3(i)]) - v0 + 1];
      for (std::size_t v = 0; v + 1 < first.size(); ++v) first[v + 1] += first[v];
      std::vector<Index> to(first.back());
      // first[a] is list a's cursor while filling and then holds where list a + 1 starts; one shift puts every
      // start back. No second offset array.
      for (const Triangle& tri : tin_.triangles)
        for (Index i = 0; i < 3; ++i)
          if (mine(tri[next3(i)])) to[first[static_cast<std::size_t>(tri[next3(i)]) - v0]++] = tri[prev3(i)];
      for (std::size_t v = first.size() - 1; v > 0; --v) first[v] = first[v - 1];
      first[0] = 0;
      // In order of (a, b), as the listing of a sort of all half-edges would give them.
      in_order(v1 - v0, [&](int, std::size_t lo, std::size_t hi, Problems& found) {
        for (std::size_t k = lo; k < hi; ++k) {
          Index* out = to.data() + first[k];
          const std::size_t n = first[k + 1] - first[k];
          std::sort(out, out + n);
          for (std::size_t j = 1; j < n; ++j)
            if (out[j] == out[j - 1])
              found.add("edge (" + std::to_string(v0 + k) + ", " + std::to_string(out[j]) +
                        ") is used twice in the same direction (non-manifold or inconsistently oriented)");
        }
      });
      // A boundary edge a -> b is looked for in the round that holds b's list.
      Found part[2];
      in_halves(split_, [&](int k) {
        const HalfRange r = half_of(nt, k, split_);
        for (std::size_t t = r.begin; t < r.end; ++t)
          for (Index i = 0; i < 3; ++i) {
            if (tin_.neighbours[t][i] != kNone) continue;
            boundary[k] += round == 0;
            const Index a = tin_.triangles[t][next3(i)], b = tin_.triangles[t][prev3(i)];
            if (!mine(b)) continue;
            const std::size_t lb = static_cast<std::size_t>(b) - v0;
            if (std::binary_search(to.begin() + static_cast<std::ptrdiff_t>(first[lb]),
                                   to.begin() + static_cast<std::ptrdiff_t>(first[lb + 1]), a)) {
              if (part[k].at.size() < kMaxListed) part[k].at.push_back({t, static_cast<std::size_t>(i)});
              ++part[k].count;
            }
          }
      });
      for (const Found& f : part) {
        boundary_at[round].insert(boundary_at[round].end(), f.at.begin(), f.at.end());
        boundary_problems += f.count;
      }
    }
    std::vector<std::array<std::size_t, 2>> at;
    std::merge(boundary_at[0].begin(), boundary_at[0].end(), boundary_at[1].begin(), boundary_at[1].end(),
               std::back_inserter(at));
    Problems found;
    for (std::size_t k = 0; k < at.size() && k < kMaxListed; ++k) {
      const auto [t, i] = at[k];
      const Index a = tin_.triangles[t][next3(static_cast<Index>(i))], b = tin_.triangles[t][prev3(static_cast<Index>(i))];
      found.add("edge (" + std::to_string(a) + ", " + std::to_string(b) + ") of " + tri_name(t) +
                " is marked boundary but another triangle shares it");
    }
    found.count = boundary_problems;
    add(found);
    v_.boundary_edges = boundary[0] + boundary[1];
  }

  // Walk the fan of each vertex through the neighbour table; it must reach every incident triangle.
  void check_vertices_and_boundary() {
    const std::size_t nv = tin_.vertices.size(), nt = tin_.triangles.size();
    std::vector<Index> incident(nv, 0), some_triangle(nv, kNone), boundary_out(nv, kNone);
    std::vector<int> boundary_out_count(nv, 0);
    in_halves(split_, [&](int k) {
      const VertexHalf mine = vertex_half(k);
      for (std::size_t t = 0; t < nt; ++t)
        for (Index i = 0; i < 3; ++i) {
          const Index v = tin_.triangles[t][i];
          if (mine.owns(v)) {
            ++incident[v];
            some_triangle[v] = static_cast<Index>(t);
          }
          const Index a = tin_.triangles[t][next3(i)];
          if (tin_.neighbours[t][i] == kNone && mine.owns(a)) {
            boundary_out[a] = tin_.triangles[t][prev3(i)];
            ++boundary_out_count[a];
          }
        }
    });
    std::size_t used = 0;
    for (std::size_t v = 0; v < nv; ++v) (incident[v] == 0 ? v_.unused_vertices : used) += 1;
    // Each fan is walked from its vertex's some_triangle, in triangle order: the walks then follow the
    // triangles' memory order, not the vertices' (input order, often random). Listed by vertex, as before.
    std::vector<Index> bad[2];
    in_halves(split_, [&](int k) {
      const HalfRange r = half_of(nt, k, split_);
      for (std::size_t t = r.begin; t < r.end; ++t)
        for (const Index v : tin_.triangles[t]) {
          if (some_triangle[v] != static_cast<Index>(t)) continue;
          if (boundary_out_count[v] > 1 || fan_size(v, static_cast<Index>(t)) != incident[v]) bad[k].push_back(v);
        }
    });
    bad[0].insert(bad[0].end(), bad[1].begin(), bad[1].end());
    std::sort(bad[0].begin(), bad[0].end());
    for (const Index v : bad[0])
      if (boundary_out_count[v] > 1)
        problem("vertex " + std::to_string(v) + " lies on " + std::to_string(boundary_out_count[v]) +
                " boundary fans (not vertex-manifold)");
      else
        problem("vertex " + std::to_string(v) + ": its " + std::to_string(incident[v]) +
                " triangles do not form a single fan (not vertex-manifold)");
    if (v_.unused_vertices > 0)
      problem(std::to_string(v_.unused_vertices) + " vertices are not used by any triangle");

    // Boundary loops: each boundary vertex has exactly one outgoing boundary edge.
    std::vector<char> visited(nv, 0);
    for (std::size_t v = 0; v < nv; ++v) {
      if (boundary_out[v] == kNone || visited[v]) continue;
      ++v_.boundary_loops;
      for (Index w = static_cast<Index>(v); w != kNone && !visited[w]; w = boundary_out[w]) visited[w] = 1;
    }
    v_.components = count_components();
    if (opt_.terrain && v_.boundary_loops > v_.components) v_.holes = v_.boundary_loops - v_.components;
    const long long edges = (3 * static_cast<long long>(nt) + static_cast<long long>(v_.boundary_edges)) / 2;
    v_.euler = static_cast<long long>(used) - edges + static_cast<long long>(nt);
    if (opt_.require_single_boundary && v_.boundary_loops != 1)
      problem("boundary has " + std::to_string(v_.boundary_loops) + " loops, expected one closed loop");
    if (opt_.terrain) {
      // A planar triangulation of c regions with h holes in all: V - E + F = c - h.
      const long long expect = static_cast<long long>(2 * v_.components) - static_cast<long long>(v_.boundary_loops);
      if (v_.euler != expect)
        problem("Euler characteristic V - E + F = " + std::to_string(v_.euler) + ", expected " +
                std::to_string(expect) + " for " + std::to_string(v_.components) + " component(s) with " +
                std::to_string(v_.boundary_loops) + " boundary loop(s)");
    } else if (v_.euler > 2 * static_cast<long long>(v_.components)) {
      problem("Euler characteristic " + std::to_string(v_.euler) + " is impossible for " +
              std::to_string(v_.components) + " connected surface(s)");
    }
  }

  // Number of triangles reached by turning around v from t, both ways until the boundary.
  Index fan_size(Index v, Index start) const {
    Index count = 1;
    Index t = start;
    for (;;) {  // counter-clockwise: cross the edge that follows v
      const Index s = vertex_slot(tin_.triangles[t], v);
      const Index n = tin_.neighbours[t][prev3(s)];
      if (n == kNone) break;
      if (n == start) return count;
      t = n;
      if (++count > 1 << 20) return -1;
    }
    t = start;
    for (;;) {  // clockwise, from the start, until the other boundary edge
      const Index s = vertex_slot(tin_.triangles[t], v);
      const Index n = tin_.neighbours[t][next3(s)];
      if (n == kNone) break;
      t = n;
      if (++count > 1 << 20) return -1;
    }
    return count;
  }

  std::size_t count_components() const {
    const std::size_t nt = tin_.triangles.size();
    std::vector<char> seen(nt, 0);
    std::vector<Index> stack;
    std::size_t components = 0;
    for (std::size_t s = 0; s < nt; ++s) {
      if (seen[s]) continue;
      ++components;
      seen[s] = 1;
      stack.push_back(static_cast<Index>(s));
      while (!stack.empty()) {
        const Index t = stack.back();
        stack.pop_back();
        for (Index n : tin_.neighbours[t])
          if (n != kNone && !seen[n]) {
            seen[n] = 1;
            stack.push_back(n);
          }
      }
    }
    return components;
  }

  void check_orientation() {
    constexpr std::size_t none = std::numeric_limits<std::size_t>::max();
    struct Count {
      std::size_t down = 0, flat = 0, first_down = none, first_flat = none;
    } half[2];
    in_halves(split_, [&](int k) {
      const HalfRange r = half_of(tin_.triangles.size(), k, split_);
      Count& c = half[k];
      for (std::size_t t = r.begin; t < r.end; ++t) {
        const Triangle& tri = tin_.triangles[t];
        const int o = orient2d(tin_.vertices[tri[0]], tin_.vertices[tri[1]], tin_.vertices[tri[2]]);
        if (o > 0) continue;
        if (o < 0 && c.down++ == 0) c.first_down = t;
        if (o == 0 && c.flat++ == 0) c.first_flat = t;
      }
    });
    const std::size_t down = half[0].down + half[1].down, flat = half[0].flat + half[1].flat;
    const std::size_t first_down = std::min(half[0].first_down, half[1].first_down);
    const std::size_t first_flat = std::min(half[0].first_flat, half[1].first_flat);
    // Only the first of each kind is listed, in triangle order.
    if (first_down < first_flat) problem(tri_name(first_down) + " faces down (clockwise in XY)");
    if (first_flat != none) problem(tri_name(first_flat) + " is degenerate (zero area in XY)");
    if (first_down > first_flat && first_down != none) problem(tri_name(first_down) + " faces down (clockwise in XY)");
    if (down > 1) problem(std::to_string(down) + " triangles face down in all");
    if (flat > 1) problem(std::to_string(flat) + " triangles have zero XY area in all");
  }

  // Interior half-edges cancel in pairs, so comparing the triangles' area with the boundary's proves nothing;
  // what does: an upward, vertex-manifold TIN covers a point as often as its boundary loops wind around it.
  // With no interior vertex wrapped twice, loops that neither cross nor touch, and winding exactly 1 just
  // inside every loop, each point of the plane is covered at most once, whatever the holes and components.
  void check_plan_overlap() {
    const std::size_t nv = tin_.vertices.size();
    // How often each vertex's fan wraps around it: the corners (v, a, b) whose angle holds the ray from v
    // towards +x, i.e. a.y <= v.y < b.y. Every triangle is strictly counter-clockwise here (checked
    // before), so each corner's angle is below pi and that test is exact: an interior fan crosses the ray
    // once per turn. Comparisons only (a sum of atan2 corner angles took a third of the check). Each half
    // of the triangles counts into its own array (the second only when split).
    std::vector<std::uint8_t> turns[2];
    turns[0].assign(nv, 0);
    if (split_) turns[1].assign(nv, 0);
    std::vector<char> on_boundary(nv, 0);
    std::vector<BoundaryEdge> edges[2];
    in_halves(split_, [&](int k) {
      const HalfRange r = half_of(tin_.triangles.size(), k, split_);
      std::uint8_t* count = turns[k].data();
      for (std::size_t t = r.begin; t < r.end; ++t) {
        const Triangle& tri = tin_.triangles[t];
        const double y[3] = {tin_.vertices[tri[0]].y, tin_.vertices[tri[1]].y, tin_.vertices[tri[2]].y};
        for (Index i = 0; i < 3; ++i) {
          if (tin_.neighbours[t][i] == kNone) edges[k].push_back({tri[next3(i)], tri[prev3(i)], static_cast<Index>(t)});
          if (y[next3(i)] <= y[i] && y[prev3(i)] > y[i] && count[tri[i]] < 255) ++count[tri[i]];
        }
      }
    });
    edges_ = std::move(edges[0]);
    edges_.insert(edges_.end(), edges[1].begin(), edges[1].end());
    for (const BoundaryEdge& e : edges_) on_boundary[e.a] = on_boundary[e.b] = 1;
    for (std::size_t v = 0; v < nv; ++v) {
      const int wraps = split_ ? turns[0][v] + turns[1][v] : turns[0][v];
      if (!on_boundary[v] && wraps > 1) {
        problem("interior vertex " + std::to_string(v) + " is wrapped " + std::to_string(wraps) +
                " times: triangles overlap in plan");
        return;
      }
    }
    if (check_boundary_crossings()) check_loop_winding();
  }

  struct BoundaryEdge {
    Index a, b, t;  // directed a -> b with triangle t on its left
  };

  // Sweep over x: every pair of boundary edges whose x ranges overlap is tested exactly. False on a crossing.
  bool check_boundary_crossings() {
    const auto& V = tin_.vertices;
    std::vector<std::size_t> order(edges_.size());
    for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
    auto xmin = [&](std::size_t k) { return std::min(V[edges_[k].a].x, V[edges_[k].b].x); };
    std::sort(order.begin(), order.end(), [&](std::size_t i, std::size_t j) { return xmin(i) < xmin(j); });
    for (std::size_t oi = 0; oi < order.size(); ++oi) {
      const BoundaryEdge& e = edges_[order[oi]];
      const double xmax = std::max(V[e.a].x, V[e.b].x);
      const double ylo = std::min(V[e.a].y, V[e.b].y), yhi = std::max(V[e.a].y, V[e.b].y);
      for (std::size_t oj = oi + 1; oj < order.size() && xmin(order[oj]) <= xmax; ++oj) {
        const BoundaryEdge& f = edges_[order[oj]];
        if (std::max(V[f.a].y, V[f.b].y) < ylo || std::min(V[f.a].y, V[f.b].y) > yhi) continue;
        if (!segments_meet(e, f)) continue;
        problem("boundary edges (" + std::to_string(e.a) + ", " + std::to_string(e.b) + ") and (" +
                std::to_string(f.a) + ", " + std::to_string(f.b) + ") cross or touch: triangles overlap in plan");
        return false;
      }
    }
    return true;
  }

  // Whether two boundary edges share more than the one vertex consecutive edges of a loop share.
  bool segments_meet(const BoundaryEdge& e, const BoundaryEdge& f) const {
    const auto& V = tin_.vertices;
    const Index shared = e.a == f.a || e.a == f.b ? e.a : e.b == f.a || e.b == f.b ? e.b : kNone;
    if (shared != kNone) {  // they overlap only when collinear and leaving the shared vertex the same way
      const Vec3& q = V[shared];
      const Vec3& p = V[e.a == shared ? e.b : e.a];
      const Vec3& s = V[f.a == shared ? f.b : f.a];
      auto sgn = [](double d) { return (d > 0) - (d < 0); };
      return orient2d(p, q, s) == 0 && sgn(p.x - q.x) == sgn(s.x - q.x) && sgn(p.y - q.y) == sgn(s.y - q.y);
    }
    const Vec3 &p = V[e.a], &q = V[e.b], &r = V[f.a], &s = V[f.b];
    const int o1 = orient2d(p, q, r), o2 = orient2d(p, q, s), o3 = orient2d(r, s, p), o4 = orient2d(r, s, q);
    if (o1 * o2 > 0 || o3 * o4 > 0) return false;
    if (o1 != 0 || o2 != 0) return true;
    // Collinear: they meet when their bounding boxes do (the sweep already saw the x ranges overlap).
    return std::max(std::min(p.x, q.x), std::min(r.x, s.x)) <= std::min(std::max(p.x, q.x), std::max(r.x, s.x)) &&
           std::max(std::min(p.y, q.y), std::min(r.y, s.y)) <= std::min(std::max(p.y, q.y), std::max(r.y, s.y));
  }

  // The winding number of all loops at the centroid of one boundary triangle of each loop must be 1: a
  // component lying on another (or inside none of its loops' interiors) winds 2 (or 0) there.
  void check_loop_winding() {
    const auto& V = tin_.vertices;
    // Horizontal strips of edges, so each query looks only at the edges its ray can cross.
    double ylo = std::numeric_limits<double>::infinity(), yhi = -ylo;
    for (const BoundaryEdge& e : edges_) ylo = std::min({ylo, V[e.a].y, V[e.b].y}), yhi = std::max({yhi, V[e.a].y, V[e.b].y});
    const std::size_t strips = std::clamp<std::size_t>(
        static_cast<std::size_t>(2 * std::sqrt(static_cast<double>(edges_.size()))), 1, 4096);
    const double h = (yhi - ylo) / static_cast<double>(strips);
    auto strip_of = [&](double y) {
      if (!(h > 0)) return std::size_t{0};
      return std::min(strips - 1, static_cast<std::size_t>(std::max(0.0, (y - ylo) / h)));
    };
    std::vector<std::vector<std::uint32_t>> in_strip(strips);
    for (std::size_t k = 0; k < edges_.size(); ++k) {
      const double a = V[edges_[k].a].y, b = V[edges_[k].b].y;
      for (std::size_t s = strip_of(std::min(a, b)); s <= strip_of(std::max(a, b)); ++s)
        in_strip[s].push_back(static_cast<std::uint32_t>(k));
    }
    std::vector<Index> next(V.size(), kNone);
    for (const BoundaryEdge& e : edges_) next[e.a] = static_cast<Index>(&e - edges_.data());
    std::vector<char> visited(edges_.size(), 0);
    for (std::size_t k = 0; k < edges_.size(); ++k) {
      if (visited[k]) continue;
      // The centroid of the first triangle along the loop whose rounded centroid is strictly inside it
      // (a sliver's may not be); a loop of slivers only is not tested.
      Vec3 c{};
      Index t = kNone;
      for (Index j = static_cast<Index>(k); j != kNone && !visited[j]; j = next[edges_[j].b]) {
        visited[j] = 1;
        if (t != kNone) continue;
        const Triangle& tri = tin_.triangles[edges_[j].t];
        const Vec3 m{(V[tri[0]].x + V[tri[1]].x + V[tri[2]].x) / 3, (V[tri[0]].y + V[tri[1]].y + V[tri[2]].y) / 3, 0};
        if (orient2d(V[tri[0]], V[tri[1]], m) > 0 && orient2d(V[tri[1]], V[tri[2]], m) > 0 &&
            orient2d(V[tri[2]], V[tri[0]], m) > 0)
          c = m, t = edges_[j].t;
      }
      if (t == kNone) continue;
      int winding = 0;  // Sunday's crossing rule with exact orientation
      for (std::uint32_t m : in_strip[strip_of(c.y)]) {
        const Vec3 &a = V[edges_[m].a], &b = V[edges_[m].b];
        if (a.y <= c.y && b.y > c.y && orient2d(a, b, c) > 0) ++winding;
        if (a.y > c.y && b.y <= c.y && orient2d(a, b, c) < 0) --winding;
      }
      if (winding != 1) {
        problem("the boundary winds " + std::to_string(winding) + " times around " + tri_name(t) +
                ": triangles overlap in plan or a hole lies outside its component");
        return;
      }
    }
  }

  const Tin& tin_;
  const ValidateOptions& opt_;
  const bool split_;  // the linear passes in two halves on two threads
  Validation v_;
  std::vector<BoundaryEdge> edges_;
};

}  // namespace

Validation validate(const Tin& tin, const ValidateOptions& options) { return Checker(tin, options).run(); }

}  // namespace tinopt
