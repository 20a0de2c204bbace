#include "contour/contour_interval.h"

#include <cmath>
#include <initializer_list>

namespace tinopt {
namespace {

// Levels k * interval inside [zmin, zmax].
double level_count(double zmin, double zmax, double interval) {
  return std::floor(zmax / interval) - std::ceil(zmin / interval) + 1;
}

}  // namespace

double auto_contour_interval(double zmin, double zmax) {
  const double range = zmax - zmin;
  if (!(range > 0) || !std::isfinite(range)) return 1;
  const double decade = std::pow(10.0, std::floor(std::log10(range / 30)));
  double best = decade, best_miss = INFINITY;
  for (double scale : {0.1, 1.0, 10.0})
    for (double step : {1.0, 2.0, 2.5, 5.0}) {
      const double interval = step * scale * decade;
      const double miss = std::abs(level_count(zmin, zmax, interval) - 30);
      if (miss < best_miss) best = interval, best_miss = miss;
    }
  return best;
}

}  // namespace tinopt
