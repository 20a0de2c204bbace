// Writing contours and TIN triangles as OGR vector layers (Shapefile, GeoPackage, GeoJSON, FlatGeobuf,
// DXF, CSV). A dataset is complete or absent: it is created under temporary names and renamed into place,
// sidecar files (.shx .dbf .prj .cpg) included.
#pragma once
#include <string>
#include <vector>

#include "contour/contour.h"
#include "core/tin.h"

namespace tinopt {

// Formats: "ESRI Shapefile" (.shp; the CRS in a .prj), "GPKG" (.gpkg; written in transactions),
// "GeoJSON" (.geojson .json), "FlatGeobuf" (.fgb), "DXF" (.dxf: no attribute table, so the lines always
// carry their height as Z and no fields are written; no CRS), "CSV" (.csv, geometry as a WKT column;
// no CRS). -f also takes "shp", "shapefile", "geopackage", "fgb" (any case).
struct VectorWriteOptions {
  std::string driver;        // OGR driver name; empty = from the extension (.shp .gpkg .geojson .json .fgb .dxf .csv)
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
