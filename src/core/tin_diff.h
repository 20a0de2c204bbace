// How far apart two TINs over the same points are vertically (the optimised against the Delaunay one).
#pragma once
#include <cstddef>
#include <vector>

#include "core/tin.h"
#include "core/tin_sample.h"

namespace tinopt {

struct TinDifference {
  double max_abs = 0;          // max |z_b - z_a| over the grid nodes inside both TINs
  double rms = 0;              // root mean square of z_b - z_a over those nodes
  double mean_abs = 0;
  std::size_t nodes = 0;       // grid nodes inside both
  std::size_t changed = 0;     // nodes where |z_b - z_a| > 1e-9 of the height range
  Grid grid;                   // where it was sampled
  std::vector<float> diff;     // z_b - z_a per node (NaN outside either), row by row; empty unless kept
};

// A grid of about `target_nodes` square cells over the TIN's bounding box.
Grid grid_over(const Tin& tin, std::size_t target_nodes);

// Samples both TINs on the grid. The surfaces are piecewise linear and agree at the vertices, so the
// figures converge to the exact ones as the grid gets finer; keep_diff keeps the per-node map.
TinDifference tin_difference(const Tin& a, const Tin& b, const Grid& grid, bool keep_diff = false);
// The same from each TIN's sample_grid on `grid`, for two TINs that are not in memory together;
// `height_span`: zmax - zmin of a's vertices.
TinDifference tin_difference(const std::vector<double>& za, const std::vector<double>& zb, const Grid& grid,
                             double height_span, bool keep_diff = false);

}  // namespace tinopt
