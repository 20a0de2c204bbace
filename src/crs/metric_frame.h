// A metric frame for geographic data: lon/lat degrees <-> metres, with GeographicLib (no GDAL here).
//
// Delaunay and the optimiser's energies need coordinates in which distances are (nearly) true: degrees
// are not, since a degree of longitude shrinks with cos(lat). The frame is conformal, so angles and
// hence the Delaunay criterion are locally preserved. Choice (metric_frame_for):
//   - the data's centre lies in the UPS area (lat >= 84 or < -80), or the data spans more than 60° of
//     longitude in one hemisphere: UPS (polar stereographic) of that hemisphere;
//   - the data spans more than one UTM zone width (6°) of longitude: a transverse Mercator (k0 = 1)
//     centred on the data's middle longitude;
//   - otherwise the UTM zone of the data's centre, used for every point (a fixed zone and hemisphere,
//     so there is no jump at a zone border or at the equator).
// Longitude extents are measured on the circle, so data across the antimeridian is one narrow band.
// Points are Vec3 {x = lon, y = lat, z}; the metric frame is {x = easting, y = northing, z * z_scale}.
#pragma once
#include <array>
#include <string>
#include <vector>

#include "core/vec3.h"

namespace tinopt {

struct Ellipsoid {
  double a = 6378137.0;              // semi-major axis, metres
  double f = 1 / 298.257223563;      // flattening (WGS 84)
};

struct MetricFrame {
  enum class Kind { Utm, Ups, TransverseMercator };
  Kind kind = Kind::Utm;
  int zone = 31;          // UTM zone 1..60 (Kind::Utm)
  bool northp = true;     // hemisphere (Utm: false northing 0 or 10 000 km; Ups: which pole)
  double lon0 = 0;        // central meridian, degrees (Utm and TransverseMercator)
  double z_scale = 1;     // metres per vertical unit: to_metric multiplies z by it, from_metric divides
  Ellipsoid ellipsoid{};
};

// What the choice reads from the points, gathered in any order and any number of parts, so that points
// read file by file get the frame of all of them at once: the latitude range, and per one-degree bin of
// longitude its westmost and eastmost point's longitude as given (the choice measures from those values).
class LonLatExtent {
 public:
  // Adds points; throws Error naming `what` and the point's index there when one is not a longitude/latitude
  // in degrees (non-finite, or a latitude outside [-90, 90]).
  void add(const std::vector<Vec3>& lonlat, const std::string& what = "point");
  bool empty() const { return lat_lo_ > lat_hi_; }
  // The frame (see above) for everything added. Throws Error when nothing was, or the points span both
  // hemispheres and more than 60° of longitude.
  MetricFrame frame(const Ellipsoid& ellipsoid = {}) const;

 private:
  double lat_lo_ = 90.5, lat_hi_ = -90.5;
  // Per bin of wrap180(lon) + 180: the least and greatest (wrapped, as given) longitude, when any_.
  std::array<std::array<double, 2>, 360> west_{}, east_{};
  std::array<bool, 360> any_{};
  void longitude_arc(double& west, double& extent) const;
};

// The frame for these lon/lat points (LonLatExtent of them).
MetricFrame metric_frame_for(const std::vector<Vec3>& lonlat, const Ellipsoid& ellipsoid = {});

// In place: lon/lat -> metres and back. Sub-micrometre round trip inside the frame's domain.
void to_metric(const MetricFrame& frame, std::vector<Vec3>& points);
void from_metric(const MetricFrame& frame, std::vector<Vec3>& points);
Vec3 to_metric(const MetricFrame& frame, Vec3 lonlat);
Vec3 from_metric(const MetricFrame& frame, Vec3 xy);

// The frame's point scale k at a lon/lat point: frame metres per true metre (0.9996 on a UTM central meridian).
double point_scale(const MetricFrame& frame, Vec3 lonlat);

// "UTM zone 32N", "UPS north", "transverse Mercator at lon0 12.3".
std::string describe(const MetricFrame& frame);

}  // namespace tinopt
