// --max-edge: triangles with an edge longer than a length removed, so that bays and voids open up
// (lastools' -kill, "maximum triangle edge length" elsewhere).
#pragma once
#include <array>
#include <cstddef>
#include <vector>

#include "core/tin.h"

namespace tinopt {

struct TrimResult {
  std::size_t removed = 0;
  std::size_t kept = 0;  // longer than max_edge, kept so that no point leaves the TIN and it stays manifold
};

// Removes every triangle with an edge longer than max_edge (in XY; edges in `constrained` do not count:
// a breakline or boundary edge is meant to be there), repeating until none more can go:
// a triangle is kept when removing it would leave one of its corners without a triangle, or would join
// two parts of the TIN at a single vertex (its corner on the boundary, both its edges there interior).
// Interior triangles may go too, so a void inside the data (a lake) opens as a hole. The triangles keep
// their order; `constrained` (vertex pairs) loses the edges no triangle has any more.
// The peeling order is the triangles' corners' XY, not their index: a part of the TIN that holds a cluster of
// long triangles with their neighbours (a tile with its halo) trims it as the whole TIN does. `removed`: 1
// for each triangle (numbered before the call) that went.
TrimResult trim_long_triangles(Tin& tin, double max_edge, std::vector<std::array<Index, 2>>* constrained = nullptr,
                               std::vector<char>* removed = nullptr);

// 1 for each triangle with an edge longer than max_edge that is not in `constrained`: trim_long_triangles' candidates.
std::vector<char> long_triangles(const Tin& tin, double max_edge, const std::vector<std::array<Index, 2>>* constrained = nullptr);

// Hull slivers: a triangle on the boundary whose apex lies within max_ratio × the length of its boundary
// edge from that edge (height over base) exists only because the outline points there are nearly, not
// exactly, collinear. Removes them, repeatedly (each removal puts two more edges on the boundary), under
// the same rule as above: no corner left without a triangle, no pinch; constrained edges never count as
// a base. Returns how many went. docs/architecture.md ("Hull slivers") has the measurement behind the default.
std::size_t trim_hull_slivers(Tin& tin, double max_ratio, std::vector<std::array<Index, 2>>* constrained = nullptr);

// Triangle t's smallest height over base over its boundary edges (HUGE_VAL when it has none).
double hull_sliver_ratio(const Tin& tin, std::size_t t);

}  // namespace tinopt
