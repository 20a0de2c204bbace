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
TrimResult trim_long_triangles(Tin& tin, double max_edge, std::vector<std::array<Index, 2>>* constrained = nullptr);

}  // namespace tinopt
