// Sampling a TIN's piecewise-linear surface on a regular grid (rasterising), by scan-converting each
// triangle over the grid nodes it covers — no point location per node.
#pragma once
#include <cstddef>
#include <limits>
#include <span>
#include <vector>

#include "core/tin.h"

namespace tinopt {

// Nodes at (x0 + i dx, y0 + j dy), i < nx, j < ny; values row by row (j major). dx and dy may be negative
// (dy < 0: rows run from north to south, as in a north-up raster).
struct Grid {
  double x0 = 0, y0 = 0, dx = 1, dy = 1;
  std::size_t nx = 0, ny = 0;
};

// z of the TIN at every node; NaN outside the TIN. A node on an edge shared by two triangles gets the
// value from either (they agree up to rounding).
std::vector<double> sample_grid(const Tin& tin, const Grid& grid);
// The same from the listed triangles only (in increasing order: the same values as from all of them when
// the list holds every triangle that covers a node).
std::vector<double> sample_grid(const Tin& tin, const Grid& grid, std::span<const Index> triangles);

// sample_grid of two TINs (a comparison's two sides), each on its own thread when they are large.
struct GridPair {
  std::vector<double> a, b;
};
GridPair sample_grids(const Tin& a, const Tin& b, const Grid& grid);

// The rows of the grid triangle t covers nodes of, as [first, last]; first > last when it covers none of
// them (or is degenerate in XY).
struct RowSpan {
  std::ptrdiff_t first = 0, last = -1;
};
RowSpan triangle_rows(const Tin& tin, Index t, const Grid& grid);

// Rows [row0, row0 + rows) of the grid, from the listed triangles only: writes z as float into
// out[(j - row0) * nx + i] at every node a triangle covers and leaves the other values as they were.
void sample_rows(const Tin& tin, const Grid& grid, std::span<const Index> triangles, std::size_t row0,
                 std::size_t rows, float* out);

}  // namespace tinopt
