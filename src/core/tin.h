// The compact TIN: flat arrays the optimiser edits in place.
//
// Conventions (the same as CGAL's triangulation data structure):
//   triangles[t] = {a, b, c}, counter-clockwise in XY for a terrain TIN;
//   edge i of triangle t joins triangles[t][(i+1)%3] and triangles[t][(i+2)%3] (it is opposite vertex i);
//   neighbours[t][i] is the triangle across edge i, or kNone on the boundary.
#pragma once
#include <algorithm>
#include <array>
#include <cstdint>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "core/vec3.h"

namespace tinopt {

using Index = std::int32_t;
inline constexpr Index kNone = -1;

using Triangle = std::array<Index, 3>;

// A key for the undirected edge {a, b} of vertices a, b >= 0: the same for (a, b) and (b, a).
inline std::uint64_t undirected_edge_key(Index a, Index b) {
  return (static_cast<std::uint64_t>(std::min(a, b)) << 32) | static_cast<std::uint32_t>(std::max(a, b));
}

struct Tin {
  std::vector<Vec3> vertices;
  std::vector<Triangle> triangles;
  std::vector<Triangle> neighbours;  // same length as triangles
  std::string crs;                   // WKT of the horizontal/vertical CRS, empty when unknown
};

inline Index next3(Index i) { return i == 2 ? 0 : i + 1; }
inline Index prev3(Index i) { return i == 0 ? 2 : i - 1; }

// Index (0..2) of vertex v in triangle t, or kNone.
inline Index vertex_slot(const Triangle& t, Index v) {
  return t[0] == v ? 0 : t[1] == v ? 1 : t[2] == v ? 2 : kNone;
}

// Index (0..2) of the edge of triangle t whose neighbour is n, or kNone.
inline Index neighbour_slot(const Triangle& nb, Index n) {
  return nb[0] == n ? 0 : nb[1] == n ? 1 : nb[2] == n ? 2 : kNone;
}

// Calls f(t, i, n) once for every interior edge whose lower-numbered triangle t lies in [lo, hi):
// slot i of triangle t, neighbour n > t.
template <class F>
void for_each_interior_edge(const Tin& tin, F&& f, std::size_t lo = 0, std::size_t hi = static_cast<std::size_t>(-1)) {
  hi = std::min(hi, tin.triangles.size());
  for (std::size_t t = lo; t < hi; ++t)
    for (Index i = 0; i < 3; ++i) {
      const Index n = tin.neighbours[t][i];
      if (n != kNone && n > static_cast<Index>(t)) f(static_cast<Index>(t), i, n);
    }
}

// Lowest and highest vertex z; {inf, -inf} for a TIN without vertices.
inline std::pair<double, double> height_range(const Tin& tin) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const Vec3& v : tin.vertices) lo = std::min(lo, v.z), hi = std::max(hi, v.z);
  return {lo, hi};
}

// Fills tin.neighbours from tin.triangles by matching opposite half-edges.
// Throws Error when an edge is shared by more than two triangles or used twice in the same direction
// (non-manifold or inconsistently oriented input); `source` names the input in the message.
void build_neighbours(Tin& tin, const std::string& source = "TIN");

// Tools differ in winding: when the triangles' signed XY area is negative overall (clockwise), reverses
// every triangle so the TIN faces up. Returns true when it did.
bool make_counter_clockwise(Tin& tin);

}  // namespace tinopt
