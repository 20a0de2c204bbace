#include "crs/metric_frame.h"

#include <GeographicLib/PolarStereographic.hpp>
#include <GeographicLib/TransverseMercator.hpp>
#include <GeographicLib/UTMUPS.hpp>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>

#include "core/error.h"
#include "core/fork_join.h"

namespace tinopt {
namespace {

using GeographicLib::PolarStereographic;
using GeographicLib::TransverseMercator;

constexpr double kUtmK0 = 0.9996, kUpsK0 = 0.994;
constexpr double kUtmFalseEasting = 500000, kUtmFalseNorthingSouth = 10000000, kUpsFalse = 2000000;

double wrap180(double lon) {  // -> [-180, 180)
  double r = std::fmod(lon + 180.0, 360.0);
  if (r < 0) r += 360.0;
  return r - 180.0;
}

const TransverseMercator& tm_for(const MetricFrame& f, double k0) {
  // GeographicLib projections are immutable and thread-safe; cache the last one built.
  thread_local TransverseMercator tm(f.ellipsoid.a, f.ellipsoid.f, k0);
  thread_local std::array<double, 3> key{f.ellipsoid.a, f.ellipsoid.f, k0};
  if (key != std::array<double, 3>{f.ellipsoid.a, f.ellipsoid.f, k0}) {
    tm = TransverseMercator(f.ellipsoid.a, f.ellipsoid.f, k0);
    key = {f.ellipsoid.a, f.ellipsoid.f, k0};
  }
  return tm;
}

const PolarStereographic& ps_for(const MetricFrame& f) {
  thread_local PolarStereographic ps(f.ellipsoid.a, f.ellipsoid.f, kUpsK0);
  thread_local std::array<double, 2> key{f.ellipsoid.a, f.ellipsoid.f};
  if (key != std::array<double, 2>{f.ellipsoid.a, f.ellipsoid.f}) {
    ps = PolarStereographic(f.ellipsoid.a, f.ellipsoid.f, kUpsK0);
    key = {f.ellipsoid.a, f.ellipsoid.f};
  }
  return ps;
}

}  // namespace

void LonLatExtent::add(const std::vector<Vec3>& lonlat, const std::string& what) {
  for (std::size_t i = 0; i < lonlat.size(); ++i) {
    const Vec3& v = lonlat[i];
    if (!std::isfinite(v.x) || !std::isfinite(v.y) || std::abs(v.y) > 90) {
      char msg[160];
      std::snprintf(msg, sizeof msg, " %zu (%.10g, %.10g) is not a longitude/latitude in degrees", i, v.x, v.y);
      throw Error(what + msg);
    }
    lat_lo_ = std::min(lat_lo_, v.y), lat_hi_ = std::max(lat_hi_, v.y);
    const std::array<double, 2> lon{wrap180(v.x), v.x};
    const int bin = std::min(359, static_cast<int>(std::floor(lon[0] + 180.0)));
    west_[bin] = any_[bin] ? std::min(west_[bin], lon) : lon;
    east_[bin] = any_[bin] ? std::max(east_[bin], lon) : lon;
    any_[bin] = true;
  }
}

// The shortest arc of longitude holding every point: start (west end, degrees) and extent (degrees).
// The widest run of empty bins on the circle is the gap; the exact ends are then measured from it. No bin
// holding a point straddles the cut, and the distance from it rises with the longitude in a bin, so each
// bin's westmost and eastmost points are the only candidates: the ends are those of every point.
void LonLatExtent::longitude_arc(double& west, double& extent) const {
  int best_len = 0, best_start = 0;
  for (int s = 0; s < 360; ++s) {  // runs of empty bins, circularly
    if (any_[s] || !any_[(s + 359) % 360]) continue;
    int len = 0;
    while (len < 360 && !any_[(s + len) % 360]) ++len;
    if (len > best_len) best_len = len, best_start = s;
  }
  if (best_len == 0) {  // every bin holds a point: the full circle
    west = -180, extent = 360;
    return;
  }
  // Cut the circle in the middle of the gap and measure the exact extent on the other side.
  const double cut = best_start - 180.0 + best_len / 2.0;
  double lo = 360, hi = -360;
  for (int bin = 0; bin < 360; ++bin) {
    if (!any_[bin]) continue;
    lo = std::min(lo, wrap180(west_[bin][1] - cut - 180.0) + 180.0);  // eastwards from the cut, in (0, 360)
    hi = std::max(hi, wrap180(east_[bin][1] - cut - 180.0) + 180.0);
  }
  west = wrap180(cut + lo);
  extent = hi - lo;
}

MetricFrame metric_frame_for(const std::vector<Vec3>& lonlat, const Ellipsoid& ellipsoid) {
  LonLatExtent x;
  x.add(lonlat);
  return x.frame(ellipsoid);
}

MetricFrame LonLatExtent::frame(const Ellipsoid& ellipsoid) const {
  if (empty()) throw Error("no points to choose a metric frame for");
  const double lat_lo = lat_lo_, lat_hi = lat_hi_;
  double west = 0, extent = 0;
  longitude_arc(west, extent);
  const double lat_c = (lat_lo + lat_hi) / 2, lon_c = wrap180(west + extent / 2);
  MetricFrame f;
  f.ellipsoid = ellipsoid;
  const int zone = GeographicLib::UTMUPS::StandardZone(lat_c, lon_c);
  if (zone == GeographicLib::UTMUPS::UPS || extent > 60) {
    if (zone != GeographicLib::UTMUPS::UPS && lat_lo < 0 && lat_hi > 0)
      throw Error("the points span both hemispheres and " + std::to_string(static_cast<int>(extent)) +
                  "° of longitude: no single metric frame fits them; project them first");
    f.kind = MetricFrame::Kind::Ups;
    f.northp = lat_c >= 0;
  } else if (extent > 6) {
    f.kind = MetricFrame::Kind::TransverseMercator;
    f.lon0 = lon_c;
  } else {
    f.kind = MetricFrame::Kind::Utm;
    f.zone = zone;
    f.northp = lat_c >= 0;
    f.lon0 = 6.0 * zone - 183.0;  // the zone's central meridian
  }
  return f;
}

Vec3 to_metric(const MetricFrame& f, Vec3 p) {
  double x = 0, y = 0;
  switch (f.kind) {
    case MetricFrame::Kind::Utm:
      tm_for(f, kUtmK0).Forward(f.lon0, p.y, p.x, x, y);
      x += kUtmFalseEasting;
      if (!f.northp) y += kUtmFalseNorthingSouth;
      break;
    case MetricFrame::Kind::Ups:
      ps_for(f).Forward(f.northp, p.y, p.x, x, y);
      x += kUpsFalse, y += kUpsFalse;
      break;
    case MetricFrame::Kind::TransverseMercator:
      tm_for(f, 1.0).Forward(f.lon0, p.y, p.x, x, y);
      break;
  }
  return {x, y, p.z * f.z_scale};
}

Vec3 from_metric(const MetricFrame& f, Vec3 p) {
  double lat = 0, lon = 0;
  switch (f.kind) {
    case MetricFrame::Kind::Utm:
      tm_for(f, kUtmK0).Reverse(f.lon0, p.x - kUtmFalseEasting, f.northp ? p.y : p.y - kUtmFalseNorthingSouth, lat,
                                lon);
      break;
    case MetricFrame::Kind::Ups:
      ps_for(f).Reverse(f.northp, p.x - kUpsFalse, p.y - kUpsFalse, lat, lon);
      break;
    case MetricFrame::Kind::TransverseMercator:
      tm_for(f, 1.0).Reverse(f.lon0, p.x, p.y, lat, lon);
      break;
  }
  return {lon, lat, f.z_scale == 1 ? p.z : p.z / f.z_scale};
}

double point_scale(const MetricFrame& f, Vec3 p) {
  double x = 0, y = 0, gamma = 0, k = 1;
  switch (f.kind) {
    case MetricFrame::Kind::Utm:
      tm_for(f, kUtmK0).Forward(f.lon0, p.y, p.x, x, y, gamma, k);
      break;
    case MetricFrame::Kind::Ups:
      ps_for(f).Forward(f.northp, p.y, p.x, x, y, gamma, k);
      break;
    case MetricFrame::Kind::TransverseMercator:
      tm_for(f, 1.0).Forward(f.lon0, p.y, p.x, x, y, gamma, k);
      break;
  }
  return k;
}

void to_metric(const MetricFrame& f, std::vector<Vec3>& points) {
  for_halves(points.size(), [&](std::size_t lo, std::size_t hi) {
    for (std::size_t i = lo; i < hi; ++i) points[i] = to_metric(f, points[i]);
  });
}

void from_metric(const MetricFrame& f, std::vector<Vec3>& points) {
  for_halves(points.size(), [&](std::size_t lo, std::size_t hi) {
    for (std::size_t i = lo; i < hi; ++i) points[i] = from_metric(f, points[i]);
  });
}

std::string describe(const MetricFrame& f) {
  char s[96];
  switch (f.kind) {
    case MetricFrame::Kind::Utm:
      std::snprintf(s, sizeof s, "UTM zone %d%c", f.zone, f.northp ? 'N' : 'S');
      break;
    case MetricFrame::Kind::Ups:
      std::snprintf(s, sizeof s, "UPS %s", f.northp ? "north" : "south");
      break;
    case MetricFrame::Kind::TransverseMercator:
      std::snprintf(s, sizeof s, "transverse Mercator at lon0 %.6g", f.lon0);
      break;
  }
  return s;
}

}  // namespace tinopt
