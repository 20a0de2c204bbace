// Structural and geometric checks of a TIN: what every stage (and the optimiser after every run) must keep.
#pragma once
#include <cstddef>
#include <string>
#include <vector>

#include "core/tin.h"

namespace tinopt {

struct ValidateOptions {
  bool terrain = true;                  // every triangle strictly counter-clockwise in XY; planar in XY
  // A Delaunay TIN of the convex hull has one boundary loop; a clipped or constrained TIN may have holes
  // and several components, which are valid unless this asks for exactly one loop.
  bool require_single_boundary = false;
  // 2: a TIN of kTwoThreadItems triangles or more is checked in halves on two threads (core/fork_join.h);
  // the Validation is the same, to the bit, for any count.
  int threads = 2;
};

struct Validation {
  bool ok = true;
  std::vector<std::string> problems;  // the first few, each one line
  std::size_t problem_count = 0;      // all of them
  std::size_t boundary_edges = 0;
  std::size_t boundary_loops = 0;
  std::size_t components = 0;
  std::size_t holes = 0;  // terrain: boundary loops beyond one per component (lakes, voids)
  std::size_t unused_vertices = 0;
  long long euler = 0;  // V - E + F over the vertices used by triangles
};

// Checks: indices in range, no repeated corner; neighbour table symmetric and consistent with the
// triangles; edge-manifold (an edge in at most two triangles, consistently oriented); vertex-manifold
// (the triangles around a vertex form a single fan); boundary made of closed loops; Euler characteristic
// consistent with the loops and components. Terrain adds: every triangle upward (strictly CCW in XY,
// exact predicate), no vertex wrapped more than once, boundary loops that neither cross nor touch each
// other, and winding number 1 just inside every loop, so that no two triangles overlap in plan, whatever
// the holes and components (a component may lie in another's hole: an island in a lake).
Validation validate(const Tin& tin, const ValidateOptions& options = {});

}  // namespace tinopt
