// Writing contours and TIN triangles as OGR vector layers (Shapefile, GeoPackage, GeoJSON, FlatGeobuf,
// DXF, CSV). A dataset is complete or absent: it is created under temporary names and renamed into place,
// sidecar files (.shx .dbf .prj .cpg) included.
#pragma once
#include <string>
#include <vector>

#include "contour.h"
#include "tin.h"

namespace tinopt {

struct VectorWriteOptions {
  std::string driver;        // OGR driver name; empty = from the extension (.shp .gpkg .geojson .json .fgb .dxf .csv)
  std::string crs;           // WKT; empty = no CRS
  bool overwrite = false;
};

struct ContourWriteOptions {
  VectorWriteOptions vector;
  std::string elev_field = "ELEV";
  bool three_d = false;      // LINESTRING Z instead of LINESTRING with the height attribute
  int index_every = 0;       // > 0: INDEX = 1 on every Nth level (level_index % N == 0), else 0
};

// The OGR driver for a path (from options.driver or the extension); throws Error naming the path.
std::string vector_driver_for(const std::string& path, const std::string& driver = "");

void write_contours(const std::vector<ContourLine>& lines, const std::string& path, const ContourWriteOptions& options);

// One POLYGON Z per triangle with SLOPE_DEG and ASPECT_DEG (degrees clockwise from north, downslope).
void write_tin_polygons(const Tin& tin, const std::string& path, const VectorWriteOptions& options);

}  // namespace tinopt
