// Sampling a TIN's piecewise-linear surface on a regular grid (rasterising), by scan-converting each
// triangle over the grid nodes it covers — no point location per node.
#pragma once
#include <cstddef>
#include <limits>
#include <vector>

#include "tin.h"

namespace tinopt {

// Nodes at (x0 + i dx, y0 + j dy), i < nx, j < ny; values row by row (j major).
struct Grid {
  double x0 = 0, y0 = 0, dx = 1, dy = 1;
  std::size_t nx = 0, ny = 0;
};

// z of the TIN at every node; NaN outside the TIN. A node on an edge shared by two triangles gets the
// value from either (they agree up to rounding).
std::vector<double> sample_grid(const Tin& tin, const Grid& grid);

}  // namespace tinopt
