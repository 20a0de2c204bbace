// Points as read from any source, with what the reader learnt about them.
#pragma once
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "core/constraints.h"
#include "core/vec3.h"

namespace tinopt {

struct PointCloud {
  std::vector<Vec3> points;
  std::string crs;          // WKT, empty when the source says nothing
  bool lonlat_named = false;  // a header named the columns lon/lat: the coordinates are probably degrees
  // Rings the TIN is clipped to, in the points' CRS (a raster's valid-pixel outline, core/grid_outline.h);
  // empty: the TIN covers the points' hull.
  std::vector<ConstraintLine> outline;
};

// A reader that streams a file hands its points over in runs of about kPointRun, so that a caller that
// spills them (tiles plan) holds a run, not a file. `run` carries the file's CRS and lonlat_named from the
// first run on; the callee takes run.points, which the reader then clears.
using PointRunFn = std::function<void(PointCloud& run)>;
inline constexpr std::size_t kPointRun = std::size_t{1} << 20;

// What a streaming reader calls after each block: the points so far go to `runs` once there are a run's
// worth (so a run may hold a block more), counted in `handed`.
inline void hand_over_run(PointCloud& cloud, const PointRunFn& runs, std::size_t& handed) {
  if (!runs || cloud.points.size() < kPointRun) return;
  handed += cloud.points.size();
  runs(cloud);
  cloud.points.clear();
}

}  // namespace tinopt
