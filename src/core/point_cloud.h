// Points as read from any source, with what the reader learnt about them.
#pragma once
#include <cstddef>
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

}  // namespace tinopt
