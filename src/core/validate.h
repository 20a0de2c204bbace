// Structural and geometric checks of a TIN: what every stage (and the optimiser after every run) must keep.
#pragma once
#include <cstddef>
#include <string>
#include <vector>

#include "core/tin.h"

namespace tinopt {

struct ValidateOptions {
  bool terrain = true;                  // every triangle strictly counter-clockwise in XY; planar in XY
  bool require_single_boundary = true;  // a Delaunay TIN's boundary is one closed loop (its convex hull)
};

struct Validation {
  bool ok = true;
  std::vector<std::string> problems;  // the first few, each one line
  std::size_t problem_count = 0;      // all of them
  std::size_t boundary_edges = 0;
  std::size_t boundary_loops = 0;
  std::size_t components = 0;
  std::size_t unused_vertices = 0;
  long long euler = 0;  // V - E + F over the vertices used by triangles
};

// Checks: indices in range, no repeated corner; neighbour table symmetric and consistent with the
// triangles; edge-manifold (an edge in at most two triangles, consistently oriented); vertex-manifold
// (the triangles around a vertex form a single fan); boundary made of closed loops; Euler characteristic
// consistent with the loops and components. Terrain adds: every triangle upward (strictly CCW in XY,
// exact predicate), no vertex wrapped more than once, and the triangles' XY area equals the area inside
// the boundary (so no two triangles overlap in plan).
Validation validate(const Tin& tin, const ValidateOptions& options = {});

}  // namespace tinopt
