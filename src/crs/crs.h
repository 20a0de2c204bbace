// CRS utilities on WKT strings (GDAL's OGRSpatialReference inside; no GDAL type leaks out).
//
// Conventions: tinopt stores a CRS as single-line WKT2 (2019), the empty string meaning "unknown".
// Coordinates are always in traditional GIS order, whatever the CRS's axis order says:
// x = longitude or easting, y = latitude or northing (OAMS_TRADITIONAL_GIS_ORDER).
#pragma once
#include <string>
#include <vector>

#include "crs/metric_frame.h"
#include "core/vec3.h"

namespace tinopt {

// Any SetFromUserInput text ("EPSG:25832", "EPSG:25832+5783", WKT, PROJ string, a .prj file path) -> WKT.
// Throws Error naming the text when GDAL does not understand it. Never goes to the network.
std::string crs_from_user_input(const std::string& srs);

// Re-exports a WKT read from a file (WKT1 or WKT2) in tinopt's form, so equal CRSs compare equal as strings.
// "" stays "". Throws Error when the text is not a CRS.
std::string crs_normalize(const std::string& wkt);

bool crs_is_geographic(const std::string& wkt);  // lon/lat degrees (also as the horizontal part of a compound)
// Metres per horizontal unit of a projected CRS (0.3048006096012192 for US survey feet); 1 for a
// geographic CRS (whose unit is the degree: test crs_is_geographic first) and for "".
double crs_linear_unit_metres(const std::string& wkt);
// Metres per vertical unit: the vertical CRS, or the vertical part of a compound CRS; `no_vertical` when
// there is none.
double crs_vertical_unit_metres(const std::string& wkt, double no_vertical = 1);
// Metres per z unit as the data most likely means it: the vertical CRS's unit when there is one; else
// metres for lon/lat, and the horizontal unit for a projected CRS (LAS and survey files in US feet
// give z in feet too, and say so only through the horizontal CRS).
double crs_z_unit_metres(const std::string& wkt);
std::string crs_name(const std::string& wkt);  // "ETRS89 / UTM zone 32N"; "unknown CRS" for ""
// The CRS's own EPSG code ("25832"); "" when it has none, for "", and for a WKT GDAL cannot parse.
std::string crs_epsg_code(const std::string& wkt);
Ellipsoid crs_ellipsoid(const std::string& wkt);  // WGS 84 for ""

// Transforms x, y (and z, where the CRSs have a vertical part) from one CRS to the other, in place.
// Throws Error naming the first point (0-based index and coordinates) the transformation fails for.
void transform_points(std::vector<Vec3>& points, const std::string& from_wkt, const std::string& to_wkt);

}  // namespace tinopt
