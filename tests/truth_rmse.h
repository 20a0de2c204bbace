// Vertical RMSE of a TIN against an analytic terrain of tools/terrains.h, everywhere and near its creases:
// the measure of the truth tests and of the tiled-run tests.
#pragma once
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/tin.h"
#include "core/tin_sample.h"
#include "terrains.h"

namespace tinopt {

struct Rmse {
  double all = 0, near = 0;  // metres; near = within 2 m of a crease
};

// covered: every grid node must lie in the TIN (samplings with the extent's corners and boundary).
template <class Truth, class Crease>
Rmse rmse(const Tin& tin, const terrains::Extent& e, Truth truth, Crease crease, bool covered = true) {
  const double step = 0.5;  // 160 k nodes: fine enough for creases sampled every 3 m, fast under sanitizers
  const Grid g{e.x0 + step / 2, e.y0 + step / 2, step, step, static_cast<std::size_t>((e.x1 - e.x0) / step) - 1,
               static_cast<std::size_t>((e.y1 - e.y0) / step) - 1};
  const std::vector<double> z = sample_grid(tin, g);
  double s = 0, sn = 0;
  std::size_t n = 0, nn = 0;
  for (std::size_t j = 0; j < g.ny; ++j)
    for (std::size_t i = 0; i < g.nx; ++i) {
      const double v = z[j * g.nx + i];
      if (!covered && std::isnan(v)) continue;
      EXPECT_FALSE(std::isnan(v)) << "grid node outside the TIN";
      const double x = g.x0 + static_cast<double>(i) * step, y = g.y0 + static_cast<double>(j) * step;
      const double d = v - truth(x, y);
      s += d * d, ++n;
      if (crease(x, y) < 2) sn += d * d, ++nn;
    }
  return {std::sqrt(s / static_cast<double>(n)), std::sqrt(sn / static_cast<double>(nn))};
}

inline Rmse road_rmse(const Tin& tin, const terrains::RoadParams& p, bool covered = true) {
  return rmse(
      tin, terrains::extent(p), [&](double x, double y) { return terrains::road_height(p, x, y); },
      [&](double x, double y) { return terrains::distance_to_crease(p, x, y); }, covered);
}

}  // namespace tinopt
