// Meshes and independent reference computations shared by the optimiser's tests (energy, swap, optimize).
#pragma once
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <map>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "triangulate/delaunay.h"
#include "core/energy.h"
#include "test_util.h"
#include "io/text_reader.h"
#include "core/tin.h"

namespace tinopt::test {

// Delaunay TIN of n random points (xy in [0, 100], z in [0, 10]).
inline Tin random_terrain(std::size_t n, std::uint64_t seed) { return triangulate(random_points(n, seed)).tin; }

// The bundled road testdata, triangulated.
inline Tin road_tin() {
  const std::string path = std::string(TINOPT_SOURCE_DIR) + "/testdata/road.xyz";
  return triangulate(read_text_points(path, {}).points).tin;
}

// Closed genus-0 mesh: an octahedron with every face cut k x k, pushed onto the unit sphere with radial
// noise of relative amplitude `noise`; faces oriented outward, neighbours filled.
inline Tin noisy_sphere(int k, double noise, std::uint64_t seed) {
  Tin tin;
  Rng rng(seed);
  // A point of the subdivided octahedron is an integer vector with |X| + |Y| + |Z| = k: a unique key.
  std::map<std::array<int, 3>, Index> index;
  auto vertex = [&](std::array<int, 3> p) {
    auto [it, fresh] = index.emplace(p, static_cast<Index>(tin.vertices.size()));
    if (fresh) {
      const Vec3 v{double(p[0]), double(p[1]), double(p[2])};
      tin.vertices.push_back(((1.0 + noise * rng.uniform(-1, 1)) / norm(v)) * v);
    }
    return it->second;
  };
  for (int sx : {-1, 1})
    for (int sy : {-1, 1})
      for (int sz : {-1, 1}) {
        std::array<int, 3> a{sx, 0, 0}, b{0, sy, 0}, c{0, 0, sz};
        // (b - a) x (c - a) . (a + b + c) = sx sy sz: outward when positive.
        if (sx * sy * sz < 0) std::swap(b, c);
        auto at = [&](int i, int j) {
          std::array<int, 3> p{};
          for (int d = 0; d < 3; ++d) p[d] = (k - i - j) * a[d] + i * b[d] + j * c[d];
          return vertex(p);
        };
        for (int i = 0; i < k; ++i)
          for (int j = 0; i + j < k; ++j) {
            tin.triangles.push_back({at(i, j), at(i + 1, j), at(i, j + 1)});
            if (i + j + 2 <= k) tin.triangles.push_back({at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)});
          }
      }
  build_neighbours(tin, "sphere");
  return tin;
}

// Builds a TIN from vertices and triangles, filling the neighbour table.
inline Tin make_tin(std::vector<Vec3> vertices, std::vector<Triangle> triangles) {
  Tin tin;
  tin.vertices = std::move(vertices);
  tin.triangles = std::move(triangles);
  build_neighbours(tin, "fixture");
  return tin;
}

// Appends to `tin` a grid of n x n square cells of side `cell` from (x0, y0), two triangles per cell,
// z = x / 10 + y / 20; cells where skip(i, j) holds are left out (holes). Call build_neighbours after.
template <class Skip>
void add_grid(Tin& tin, double x0, double y0, int n, double cell, Skip skip) {
  const Index base = static_cast<Index>(tin.vertices.size());
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) {
      const double x = x0 + i * cell, y = y0 + j * cell;
      tin.vertices.push_back({x, y, (x - x0) / 10 + (y - y0) / 20});
    }
  auto id = [&](int i, int j) { return base + Index(j * (n + 1) + i); };
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      if (skip(i, j)) continue;
      tin.triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      tin.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
}
inline void add_grid(Tin& tin, double x0, double y0, int n, double cell) {
  add_grid(tin, x0, y0, n, cell, [](int, int) { return false; });
}

// Vertices no triangle uses, removed (grids with holes leave some): indices renumbered, neighbours rebuilt.
inline void drop_unused_vertices(Tin& tin) {
  std::vector<Index> id(tin.vertices.size(), kNone);
  for (const Triangle& t : tin.triangles)
    for (Index v : t) id[v] = 0;
  std::vector<Vec3> kept;
  for (std::size_t v = 0; v < id.size(); ++v)
    if (id[v] == 0) id[v] = static_cast<Index>(kept.size()), kept.push_back(tin.vertices[v]);
  for (Triangle& t : tin.triangles)
    for (Index& v : t) v = id[v];
  tin.vertices = std::move(kept);
  build_neighbours(tin, "fixture");
}

using EdgeKey = std::pair<Index, Index>;  // unordered vertex pair, smaller first
inline EdgeKey edge_key(Index a, Index b) { return a < b ? EdgeKey{a, b} : EdgeKey{b, a}; }

// Every edge of the TIN with the triangles on either side: {left, right}, right = kNone on the boundary.
struct EdgeSides {
  Index t0 = kNone, t1 = kNone;
};
inline std::map<EdgeKey, EdgeSides> edge_sides(const Tin& tin) {
  std::map<EdgeKey, EdgeSides> sides;
  for (std::size_t t = 0; t < tin.triangles.size(); ++t)
    for (int i = 0; i < 3; ++i) {
      EdgeSides& s = sides[edge_key(tin.triangles[t][(i + 1) % 3], tin.triangles[t][(i + 2) % 3])];
      (s.t0 == kNone ? s.t0 : s.t1) = static_cast<Index>(t);
    }
  return sides;
}

inline std::set<EdgeKey> boundary_edges(const Tin& tin) {
  std::set<EdgeKey> out;
  for (const auto& [key, s] : edge_sides(tin))
    if (s.t1 == kNone) out.insert(key);
  return out;
}

inline std::set<EdgeKey> all_edges(const Tin& tin) {
  std::set<EdgeKey> out;
  for (const auto& [key, s] : edge_sides(tin)) out.insert(key);
  return out;
}

// ---- reference geometry, written independently of src/core/energy.cpp ----

// Unit normal of a stored triangle (no canonical rotation); zero when degenerate by the kSliver rule.
inline Vec3 ref_normal(const Tin& tin, Index t) {
  const Vec3 a = tin.vertices[tin.triangles[t][0]], b = tin.vertices[tin.triangles[t][1]],
             c = tin.vertices[tin.triangles[t][2]];
  const Vec3 n = cross(b - a, c - a);
  const double longest2 = std::max({dot(b - a, b - a), dot(c - a, c - a), dot(c - b, c - b)});
  if (!(norm(n) > kSliver * longest2)) return {0, 0, 0};
  return (1.0 / norm(n)) * n;
}

// Angle between two unit normals, accurate at both ends of [0, pi].
inline double ref_angle(const Vec3& n0, const Vec3& n1) { return std::atan2(norm(cross(n0, n1)), dot(n0, n1)); }

inline bool is_zero_vec(const Vec3& v) { return v.x == 0 && v.y == 0 && v.z == 0; }

// The functional of energy.h computed the slow, obvious way: per edge map, atan2 angles.
inline double ref_energy(const Tin& tin, EnergyKind kind, double gamma) {
  std::vector<double> h(tin.vertices.size(), 0.0);
  double f = 0;
  for (const auto& [key, s] : edge_sides(tin)) {
    if (s.t1 == kNone) continue;
    const Vec3 n0 = ref_normal(tin, s.t0), n1 = ref_normal(tin, s.t1);
    if (is_zero_vec(n0) || is_zero_vec(n1)) continue;  // a degenerate face adds no energy (energy.h)
    const double l = norm(tin.vertices[key.second] - tin.vertices[key.first]);
    const double a = ref_angle(n0, n1);
    if (kind == EnergyKind::Curvature) {
      // Convex when the other face's far corner lies below the first face's plane.
      Index far = kNone;
      for (Index v : tin.triangles[s.t1])
        if (v != key.first && v != key.second) far = v;
      const double b = dot(n0, tin.vertices[far] - tin.vertices[key.first]) < 0 ? a : -a;
      h[key.first] += l * b / 4;
      h[key.second] += l * b / 4;
    } else {
      const double x = kind == EnergyKind::Cosine ? 2 * std::sin(a / 2) * std::sin(a / 2) : a;
      f += std::pow(l * x, 1.0 / gamma);
    }
  }
  for (double v : h) f += std::fabs(v);
  return f;
}


// Table 1 of two TINs, to the bit.
inline void expect_same_histogram(const DihedralHistogram& got, const DihedralHistogram& want) {
  EXPECT_EQ(got.edges_deg, want.edges_deg);
  EXPECT_EQ(got.counts, want.counts);
  EXPECT_EQ(got.interior_edges, want.interior_edges);
  EXPECT_EQ(got.flat, want.flat);
  EXPECT_EQ(got.max_deg, want.max_deg);
}

inline void expect_same_table(const EnergyTable& got, const EnergyTable& want) {
  EXPECT_EQ(got.Fc_g1, want.Fc_g1);
  EXPECT_EQ(got.Fc, want.Fc);
  EXPECT_EQ(got.Fa_g1, want.Fa_g1);
  EXPECT_EQ(got.Fa, want.Fa);
  expect_same_histogram(got.dihedral, want.dihedral);
}

}  // namespace tinopt::test

namespace tinopt::test {

// "" when every segment of `line` is a chain of constrained edges of r.tin: the TIN vertices within
// 1 micrometre of the segment, in order along it, joined by constrained edges from one end to the other
// (crossings are rounded to doubles, so they lie within rounding of both lines). Else what is wrong.
inline std::string chain_problem(const TriangulateResult& r, const std::vector<Vec3>& line) {
  const std::set<EdgeKey> edges = all_edges(r.tin);
  std::set<EdgeKey> constrained;
  for (const auto& e : r.constrained_edges) constrained.insert(edge_key(e[0], e[1]));
  for (std::size_t k = 0; k + 1 < line.size(); ++k) {
    const Vec3 a = line[k], b = line[k + 1];
    const double len = std::hypot(b.x - a.x, b.y - a.y);
    std::vector<std::pair<double, Index>> on;
    for (std::size_t v = 0; v < r.tin.vertices.size(); ++v) {
      const Vec3& p = r.tin.vertices[v];
      const double t = ((p.x - a.x) * (b.x - a.x) + (p.y - a.y) * (b.y - a.y)) / (len * len);
      const double d = std::fabs((p.x - a.x) * (b.y - a.y) - (p.y - a.y) * (b.x - a.x)) / len;
      if (t > -1e-9 && t < 1 + 1e-9 && d < 1e-6) on.push_back({t, static_cast<Index>(v)});
    }
    std::sort(on.begin(), on.end());
    const std::string seg = "segment " + std::to_string(k) + ": ";
    if (on.size() < 2 || on.front().first > 1e-9 || on.back().first < 1 - 1e-9) return seg + "no vertex at an end";
    for (std::size_t i = 0; i + 1 < on.size(); ++i) {
      const EdgeKey e = edge_key(on[i].second, on[i + 1].second);
      const std::string name = std::to_string(e.first) + "-" + std::to_string(e.second);
      if (!edges.count(e)) return seg + "no TIN edge " + name;
      if (!constrained.count(e)) return seg + "edge " + name + " not reported constrained";
    }
  }
  return "";
}

}  // namespace tinopt::test
