#include "core/tin_diff.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace tinopt {

Grid grid_over(const Tin& tin, std::size_t target_nodes) {
  Grid g;
  if (tin.vertices.empty()) return g;
  double x0 = INFINITY, y0 = INFINITY, x1 = -INFINITY, y1 = -INFINITY;
  for (const Vec3& v : tin.vertices) {
    x0 = std::min(x0, v.x), x1 = std::max(x1, v.x);
    y0 = std::min(y0, v.y), y1 = std::max(y1, v.y);
  }
  const double w = x1 - x0, h = y1 - y0;
  const double area = w * h;
  const double cell = area > 0 ? std::sqrt(area / static_cast<double>(std::max<std::size_t>(target_nodes, 1)))
                               : std::max({w, h, 1.0});
  g.dx = g.dy = cell;
  // Nodes centred in the box so both edges of the extent are sampled alike.
  g.nx = static_cast<std::size_t>(std::floor(w / cell)) + 1;
  g.ny = static_cast<std::size_t>(std::floor(h / cell)) + 1;
  g.x0 = x0 + (w - static_cast<double>(g.nx - 1) * cell) / 2;
  g.y0 = y0 + (h - static_cast<double>(g.ny - 1) * cell) / 2;
  return g;
}

TinDifference tin_difference(const Tin& a, const Tin& b, const Grid& grid, bool keep_diff) {
  const GridPair z = sample_grids(a, b, grid);
  const auto [zmin, zmax] = height_range(a);
  return tin_difference(z.a, z.b, grid, zmax - zmin, keep_diff);
}

TinDifference tin_difference(const std::vector<double>& za, const std::vector<double>& zb, const Grid& grid,
                             double height_span, bool keep_diff) {
  TinDifference d;
  d.grid = grid;
  const double changed_tol = 1e-9 * std::max(height_span, 1e-300);
  if (keep_diff) d.diff.assign(za.size(), std::numeric_limits<float>::quiet_NaN());
  double sum2 = 0, sum_abs = 0;
  for (std::size_t k = 0; k < za.size(); ++k) {
    if (std::isnan(za[k]) || std::isnan(zb[k])) continue;
    const double e = zb[k] - za[k];
    ++d.nodes;
    sum2 += e * e;
    sum_abs += std::abs(e);
    d.max_abs = std::max(d.max_abs, std::abs(e));
    if (std::abs(e) > changed_tol) ++d.changed;
    if (keep_diff) d.diff[k] = static_cast<float>(e);
  }
  if (d.nodes) {
    d.rms = std::sqrt(sum2 / static_cast<double>(d.nodes));
    d.mean_abs = sum_abs / static_cast<double>(d.nodes);
  }
  return d;
}

}  // namespace tinopt
