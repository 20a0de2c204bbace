// Spatial reordering for memory locality: the optimiser visits edges block by block in random order,
// which is only cache-friendly when nearby edges, triangles and vertices sit nearby in memory.
#pragma once
#include <cstdint>
#include <vector>

#include "core/tin.h"

namespace tinopt {

// Position of (x, y) along a Hilbert curve over a 2^16 x 2^16 grid spanning [lo, hi] in each axis.
std::uint32_t hilbert_key(double x, double y, double x_lo, double y_lo, double x_hi, double y_hi);

// Where each vertex and triangle came from: new index i was old index old_vertex[i] / old_triangle[i].
struct Reordering {
  std::vector<Index> old_vertex, old_triangle;
};

// Reorders the TIN in place: vertices and triangles by Hilbert order (triangles by centroid), with the
// triangle and neighbour tables renumbered.
Reordering reorder_for_locality(Tin& tin);

// Undoes reorder_for_locality: vertex i and triangle slot i return to their old indices, so a TIN that
// no swap changed comes back identical to the bit.
void restore_order(Tin& tin, const Reordering& order);

}  // namespace tinopt
