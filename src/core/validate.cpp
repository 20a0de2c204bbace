#include "core/validate.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>

#include "core/predicates.h"

namespace tinopt {
namespace {

constexpr std::size_t kMaxListed = 10;

class Checker {
 public:
  Checker(const Tin& tin, const ValidateOptions& o) : tin_(tin), opt_(o) {}

  Validation run() {
    if (!check_indices()) return std::move(v_);
    check_neighbours();
    check_edges();
    if (v_.problem_count == 0) check_vertices_and_boundary();
    if (opt_.terrain) check_orientation();
    if (opt_.terrain && v_.problem_count == 0) check_planar_area();
    v_.ok = v_.problem_count == 0;
    return std::move(v_);
  }

 private:
  void problem(const std::string& what) {
    if (v_.problems.size() < kMaxListed) v_.problems.push_back(what);
    ++v_.problem_count;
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
    for (std::size_t t = 0; t < tin_.triangles.size(); ++t) {
      const Triangle& tri = tin_.triangles[t];
      for (Index v : tri)
        if (v < 0 || static_cast<std::size_t>(v) >= nv) {
          problem(tri_name(t) + " refers to vertex " + std::to_string(v) + " of " + std::to_string(nv));
          v_.ok = false;
          return false;
        }
      if (tri[0] == tri[1] || tri[1] == tri[2] || tri[0] == tri[2]) problem(tri_name(t) + " repeats a vertex");
    }
    return true;
  }

  void check_neighbours() {
    const std::size_t nt = tin_.triangles.size();
    for (std::size_t t = 0; t < nt; ++t)
      for (Index i = 0; i < 3; ++i) {
        const Index n = tin_.neighbours[t][i];
        if (n == kNone) continue;
        if (n < 0 || static_cast<std::size_t>(n) >= nt || static_cast<std::size_t>(n) == t) {
          problem(tri_name(t) + " edge " + std::to_string(i) + " has invalid neighbour " + std::to_string(n));
          continue;
        }
        const Index j = neighbour_slot(tin_.neighbours[n], static_cast<Index>(t));
        if (j == kNone) {
          problem(tri_name(t) + " names " + tri_name(n) + " as neighbour, but not the other way round");
          continue;
        }
        const Triangle &a = tin_.triangles[t], &b = tin_.triangles[n];
        if (a[next3(i)] != b[prev3(j)] || a[prev3(i)] != b[next3(j)])
          problem(tri_name(t) + " and " + tri_name(n) + " are neighbours but do not share that edge in opposite directions");
      }
  }

  // Every directed half-edge once; a boundary half-edge has no reversed twin anywhere.
  void check_edges() {
    const std::size_t nt = tin_.triangles.size();
    half_.clear();
    half_.reserve(3 * nt);
    for (std::size_t t = 0; t < nt; ++t)
      for (Index i = 0; i < 3; ++i) half_.push_back(key(tin_.triangles[t][next3(i)], tin_.triangles[t][prev3(i)]));
    std::sort(half_.begin(), half_.end());
    for (std::size_t k = 1; k < half_.size(); ++k)
      if (half_[k] == half_[k - 1])
        problem("edge (" + std::to_string(half_[k] >> 32) + ", " + std::to_string(half_[k] & 0xffffffffu) +
                ") is used twice in the same direction (non-manifold or inconsistently oriented)");
    for (std::size_t t = 0; t < nt; ++t)
      for (Index i = 0; i < 3; ++i) {
        if (tin_.neighbours[t][i] != kNone) continue;
        ++v_.boundary_edges;
        const Index a = tin_.triangles[t][next3(i)], b = tin_.triangles[t][prev3(i)];
        if (std::binary_search(half_.begin(), half_.end(), key(b, a)))
          problem("edge (" + std::to_string(a) + ", " + std::to_string(b) + ") of " + tri_name(t) +
                  " is marked boundary but another triangle shares it");
      }
  }

  static std::uint64_t key(Index a, Index b) {
    return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(a)) << 32) | static_cast<std::uint32_t>(b);
  }

  // Walk the fan of each vertex through the neighbour table; it must reach every incident triangle.
  void check_vertices_and_boundary() {
    const std::size_t nv = tin_.vertices.size(), nt = tin_.triangles.size();
    std::vector<Index> incident(nv, 0), some_triangle(nv, kNone), boundary_out(nv, kNone);
    std::vector<int> boundary_out_count(nv, 0);
    for (std::size_t t = 0; t < nt; ++t)
      for (Index i = 0; i < 3; ++i) {
        const Index v = tin_.triangles[t][i];
        ++incident[v];
        some_triangle[v] = static_cast<Index>(t);
        if (tin_.neighbours[t][i] == kNone) {
          const Index a = tin_.triangles[t][next3(i)];
          boundary_out[a] = tin_.triangles[t][prev3(i)];
          ++boundary_out_count[a];
        }
      }
    std::size_t used = 0;
    for (std::size_t v = 0; v < nv; ++v) {
      if (incident[v] == 0) {
        ++v_.unused_vertices;
        continue;
      }
      ++used;
      if (boundary_out_count[v] > 1) {
        problem("vertex " + std::to_string(v) + " lies on " + std::to_string(boundary_out_count[v]) +
                " boundary fans (not vertex-manifold)");
        continue;
      }
      const Index seen = fan_size(static_cast<Index>(v), some_triangle[v]);
      if (seen != incident[v])
        problem("vertex " + std::to_string(v) + ": its " + std::to_string(incident[v]) +
                " triangles do not form a single fan (not vertex-manifold)");
    }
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
    std::size_t down = 0, flat = 0;
    for (std::size_t t = 0; t < tin_.triangles.size(); ++t) {
      const Triangle& tri = tin_.triangles[t];
      const int o = orient2d(tin_.vertices[tri[0]], tin_.vertices[tri[1]], tin_.vertices[tri[2]]);
      if (o > 0) continue;
      if (o < 0 ? down++ : flat++) continue;  // list only the first of each kind
      problem(tri_name(t) + (o < 0 ? " faces down (clockwise in XY)" : " is degenerate (zero area in XY)"));
    }
    if (down > 1) problem(std::to_string(down) + " triangles face down in all");
    if (flat > 1) problem(std::to_string(flat) + " triangles have zero XY area in all");
  }

  // With every triangle upward and manifold, the plan view covers the boundary's interior a whole
  // number of times; it is once exactly when the areas match and no interior vertex winds twice.
  void check_planar_area() {
    long double tri_area = 0, loop_area = 0;
    const Vec3 o = tin_.vertices[tin_.triangles.empty() ? 0 : tin_.triangles[0][0]];
    auto cross_z = [&](const Vec3& a, const Vec3& b) {
      return static_cast<long double>(a.x - o.x) * (b.y - o.y) - static_cast<long double>(a.y - o.y) * (b.x - o.x);
    };
    std::vector<double> angle(tin_.vertices.size(), 0.0);
    std::vector<char> on_boundary(tin_.vertices.size(), 0);
    for (std::size_t t = 0; t < tin_.triangles.size(); ++t) {
      const Triangle& tri = tin_.triangles[t];
      for (Index i = 0; i < 3; ++i) {
        const Vec3& a = tin_.vertices[tri[next3(i)]];
        const Vec3& b = tin_.vertices[tri[prev3(i)]];
        const long double c = cross_z(a, b);
        tri_area += c;
        if (tin_.neighbours[t][i] == kNone) {
          loop_area += c;
          on_boundary[tri[next3(i)]] = on_boundary[tri[prev3(i)]] = 1;
        }
        const Vec3& p = tin_.vertices[tri[i]];
        const Vec3 u = a - p, w = b - p;
        angle[tri[i]] += std::atan2(u.x * w.y - u.y * w.x, u.x * w.x + u.y * w.y);
      }
    }
    const long double scale = std::max(std::fabs(tri_area), std::fabs(loop_area));
    if (std::fabs(tri_area - loop_area) > 1e-9L * scale)
      problem("triangles cover " + std::to_string(static_cast<double>(tri_area / 2)) +
              " in XY but the boundary encloses " + std::to_string(static_cast<double>(loop_area / 2)) +
              ": triangles overlap in plan");
    for (std::size_t v = 0; v < angle.size(); ++v)
      if (!on_boundary[v] && angle[v] > 3 * std::numbers::pi) {
        problem("interior vertex " + std::to_string(v) + " is wrapped " +
                std::to_string(std::lround(angle[v] / (2 * std::numbers::pi))) + " times: triangles overlap in plan");
        break;
      }
  }

  const Tin& tin_;
  const ValidateOptions& opt_;
  Validation v_;
  std::vector<std::uint64_t> half_;
};

}  // namespace

Validation validate(const Tin& tin, const ValidateOptions& options) { return Checker(tin, options).run(); }

}  // namespace tinopt
