// True measures on the ellipsoid for lon/lat data (GeographicLib), where planar formulas on degrees mean nothing.
// Points are Vec3 {x = lon, y = lat, z} in degrees; results in metres and square metres.
#pragma once
#include <vector>

#include "crs/metric_frame.h"
#include "core/tin.h"

namespace tinopt {

// Area enclosed by a ring (closing edge implied; either orientation), by geodesic edges.
double geodesic_polygon_area(const std::vector<Vec3>& ring, const Ellipsoid& ellipsoid = {});
// Length of a polyline along geodesics.
double geodesic_length(const std::vector<Vec3>& polyline, const Ellipsoid& ellipsoid = {});

struct GeodesicTinAreas {
  double xy_area = 0;       // sum of the triangles' geodesic areas, m²
  double surface_area = 0;  // each triangle's geodesic area times its slope factor (3D area / plan area in
                            // the metric frame, z in metres = z * z_scale)
};
// For a TIN whose vertices are lon/lat degrees; z_scale = metres per z unit.
GeodesicTinAreas geodesic_tin_areas(const Tin& tin, double z_scale = 1, const Ellipsoid& ellipsoid = {});

}  // namespace tinopt
