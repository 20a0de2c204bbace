// Writing contours and TIN triangles as OGR vector layers (Shapefile, GeoPackage, GeoJSON, FlatGeobuf,
// DXF, CSV). A dataset is complete or absent: it is created under temporary names and renamed into place,
// sidecar files (.shx .dbf .prj .cpg) included.
#pragma once
#include <string>
#include <vector>

#include <array>

#include "contour/contour.h"
#include "core/enum_table.h"
#include "core/tin.h"

namespace tinopt {

// The vector formats the writers take: `run --contour-format` takes the names, contour -o the extensions,
// -f the names, drivers or aliases (any case), and the CLI's help lists them from here.
struct VectorFormat {
  const char* name;                        // --contour-format
  const char* driver;                      // OGR's name
  std::array<const char*, 2> extensions;   // lower case; the first is the one run writes; nullptr: none
  const char* alias;                       // another -f name, or ""
  const char* description;
  bool crs;                                // false: the format holds no CRS (none is written)
  bool attributes;                         // false: no fields, the lines carry their height as Z
};
inline constexpr auto kVectorFormats = name_table<VectorFormat>(
    "contour format",
    {{"shp", "ESRI Shapefile", {".shp"}, "shapefile", "ESRI Shapefile (the CRS in a .prj)", true, true},
     {"gpkg", "GPKG", {".gpkg"}, "geopackage", "GeoPackage (written in transactions)", true, true},
     {"geojson", "GeoJSON", {".geojson", ".json"}, "", "GeoJSON", true, true},
     {"fgb", "FlatGeobuf", {".fgb"}, "", "FlatGeobuf", true, true},
     {"dxf", "DXF", {".dxf"}, "", "DXF (no fields: the height as Z; no CRS)", false, false},
     {"csv", "CSV", {".csv"}, "", "CSV (the geometry as a WKT column; no CRS)", false, true}});

// "ESRI Shapefile, GPKG, ..." and ".shp, .gpkg, ... or .csv" for help and messages.
std::string vector_drivers(std::string_view sep = ", ", std::string_view last = " or ");
std::string vector_extensions(std::string_view sep = ", ", std::string_view last = " or ");

struct VectorWriteOptions {
  std::string driver;        // a kVectorFormats name, driver or alias; empty = from the extension
  std::string crs;           // WKT (or any SetFromUserInput text); empty = no CRS
  bool overwrite = false;    // replace the dataset, removing old sidecars the new one does not have
};

struct ContourWriteOptions {
  VectorWriteOptions vector;
  std::string elev_field = "ELEV";
  bool three_d = false;      // LINESTRING Z instead of LINESTRING with the height attribute
  int index_every = 0;       // > 0: an INDEX field, 1 where the level number k % N == 0, else 0
  long long first_level_number = 0;  // k = level_index + this (contour_level_number() of the first level)
};

// The OGR driver for a path (from options.driver or the extension); throws Error naming the path.
std::string vector_driver_for(const std::string& path, const std::string& driver = "");

// Every error write_contours / write_tin_polygons would throw before writing (driver, existing output
// and its sidecars, missing folder, CRS GDAL does not understand): call it before a long job.
void check_vector_output(const std::string& path, const VectorWriteOptions& options);

// Fields: ID (0-based line number, integer), ELEV (the level, real; name from elev_field), INDEX.
// Features in the order of `lines` (FlatGeobuf: in the order of its spatial index; match by ID); layer
// named after the file stem.
void write_contours(const std::vector<ContourLine>& lines, const std::string& path, const ContourWriteOptions& options);

// One POLYGON Z per triangle (ring a, b, c, a, counter-clockwise), in triangle order (not FlatGeobuf), with
// SLOPE_DEG (0 = flat .. 90) and ASPECT_DEG: the downslope direction in degrees clockwise from north,
// [0, 360); -1 for a flat triangle (ArcGIS's convention: no direction).
void write_tin_polygons(const Tin& tin, const std::string& path, const VectorWriteOptions& options);

}  // namespace tinopt
