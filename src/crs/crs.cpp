#include "crs/crs.h"

#include <cmath>
#include <cstdio>
#include <memory>
#include <string_view>

#include <cpl_conv.h>
#include <ogr_spatialref.h>

#include "core/error.h"
#include "crs/gdal_util.h"

namespace tinopt {
namespace {

std::string describe_text(const std::string& text) {
  return text.size() <= 80 ? "'" + text + "'" : "'" + text.substr(0, 77) + "...'";
}

// Parses a WKT (or any user text) into an SRS with traditional GIS axis order; throws naming `what`.
OGRSpatialReference parse(const std::string& text, const char* what) {
  GdalQuiet quiet;
  OGRSpatialReference srs;
  const char* const options[] = {"ALLOW_NETWORK_ACCESS=NO", nullptr};
  if (text.empty() || srs.SetFromUserInput(text.c_str(), options) != OGRERR_NONE)
    throw Error(std::string(what) + describe_text(text) + " is not a CRS GDAL understands" +
                GdalQuiet::last_message());
  srs.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  return srs;
}

std::string to_wkt(const OGRSpatialReference& srs) {
  char* wkt = nullptr;
  const char* const options[] = {"FORMAT=WKT2_2019", "MULTILINE=NO", nullptr};
  if (srs.exportToWkt(&wkt, options) != OGRERR_NONE || !wkt) {
    CPLFree(wkt);
    throw Error("cannot export the CRS '" + std::string(srs.GetName() ? srs.GetName() : "?") + "' as WKT");
  }
  std::string out = wkt;
  CPLFree(wkt);
  return out;
}

bool has_vertical(const OGRSpatialReference& srs) { return srs.IsVertical() || srs.IsCompound(); }

}  // namespace

std::string crs_from_user_input(const std::string& srs) {
  return to_wkt(parse(srs, ""));  // the caller knows which option it came from; the text says enough
}

std::string crs_normalize(const std::string& wkt) {
  if (wkt.empty()) return wkt;
  return to_wkt(parse(wkt, "the CRS "));
}

bool crs_is_geographic(const std::string& wkt) {
  if (wkt.empty()) return false;
  return parse(wkt, "the CRS ").IsGeographic() != 0;
}

double crs_linear_unit_metres(const std::string& wkt) {
  if (wkt.empty()) return 1;
  const OGRSpatialReference srs = parse(wkt, "the CRS ");
  if (!srs.IsProjected()) return 1;
  return srs.GetTargetLinearUnits("PROJCS", nullptr);
}

double crs_vertical_unit_metres(const std::string& wkt, double no_vertical) {
  if (wkt.empty()) return no_vertical;
  const OGRSpatialReference srs = parse(wkt, "the CRS ");
  if (!has_vertical(srs)) return no_vertical;
  const double u = srs.GetTargetLinearUnits("VERT_CS", nullptr);
  return u > 0 ? u : 1;
}

double crs_z_unit_metres(const std::string& wkt) {
  if (wkt.empty() || crs_is_geographic(wkt)) return crs_vertical_unit_metres(wkt, 1);
  return crs_vertical_unit_metres(wkt, crs_linear_unit_metres(wkt));
}

std::string crs_name(const std::string& wkt) {
  if (wkt.empty()) return "unknown CRS";
  const OGRSpatialReference srs = parse(wkt, "the CRS ");
  const char* name = srs.GetName();
  return name && *name ? name : "unnamed CRS";
}

std::string crs_epsg_code(const std::string& wkt) {
  if (wkt.empty()) return {};
  GdalQuiet quiet;
  OGRSpatialReference srs;
  // importFromWkt, not SetFromUserInput: a CRS string must never be taken as a file name or URL.
  if (srs.importFromWkt(wkt.c_str()) != OGRERR_NONE) return {};
  const char* name = srs.GetAuthorityName(nullptr);
  const char* code = srs.GetAuthorityCode(nullptr);
  return name && code && std::string_view(name) == "EPSG" ? code : "";
}

Ellipsoid crs_ellipsoid(const std::string& wkt) {
  if (wkt.empty()) return {};
  const OGRSpatialReference srs = parse(wkt, "the CRS ");
  OGRErr e1 = OGRERR_NONE, e2 = OGRERR_NONE;
  const double a = srs.GetSemiMajor(&e1), inv_f = srs.GetInvFlattening(&e2);
  if (e1 != OGRERR_NONE || e2 != OGRERR_NONE || !(a > 0)) return {};
  return {a, inv_f > 0 ? 1 / inv_f : 0};
}

void transform_points(std::vector<Vec3>& points, const std::string& from_wkt, const std::string& to_wkt) {
  const OGRSpatialReference from = parse(from_wkt, "the source CRS "), to = parse(to_wkt, "the target CRS ");
  GdalQuiet quiet;
  std::unique_ptr<OGRCoordinateTransformation> ct(OGRCreateCoordinateTransformation(&from, &to));
  if (!ct)
    throw Error("no transformation from " + crs_name(from_wkt) + " to " + crs_name(to_wkt) +
                GdalQuiet::last_message());
  // Chunks keep the x/y/z scratch arrays small whatever the number of points.
  constexpr std::size_t kChunk = 1 << 16;
  std::vector<double> x, y, z;
  std::vector<int> ok;
  for (std::size_t lo = 0; lo < points.size(); lo += kChunk) {
    const std::size_t n = std::min(kChunk, points.size() - lo);
    x.resize(n), y.resize(n), z.resize(n), ok.assign(n, 0);
    for (std::size_t i = 0; i < n; ++i) x[i] = points[lo + i].x, y[i] = points[lo + i].y, z[i] = points[lo + i].z;
    ct->Transform(static_cast<int>(n), x.data(), y.data(), z.data(), ok.data());
    for (std::size_t i = 0; i < n; ++i) {
      if (!ok[i] || !std::isfinite(x[i]) || !std::isfinite(y[i]) || !std::isfinite(z[i])) {
        const Vec3& p = points[lo + i];
        char where[160];
        std::snprintf(where, sizeof where, "point %zu (%.10g, %.10g, %.10g)", lo + i, p.x, p.y, p.z);
        throw Error("cannot transform " + std::string(where) + " from " + crs_name(from_wkt) + " to " +
                    crs_name(to_wkt) + GdalQuiet::last_message());
      }
      points[lo + i] = {x[i], y[i], z[i]};
    }
  }
}

}  // namespace tinopt
