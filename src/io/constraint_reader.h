// Breaklines and boundary polygons from OGR layers (shapefile, GeoPackage, GeoJSON, DXF, ...), in the CRS
// of the points they constrain.
//
// Breaklines: every LINESTRING (and member of a MULTILINESTRING) is one line; polygons' rings are read as
// closed lines too. Boundaries: every POLYGON (and member of a MULTIPOLYGON) gives its outer ring and its
// holes, each one ring (closed implicitly: a last point equal to the first is dropped). A layer with Z gives
// 3D lines; a 2D layer gives lines whose heights the TIN supplies (ConstraintLine::has_z false). The layer's
// CRS is transformed to target_crs; a layer or points without a CRS are taken to be in the same one.
#pragma once
#include <cstddef>
#include <string>
#include <vector>

#include "core/constraints.h"

namespace tinopt {

struct ConstraintFileReport {
  std::string path, layer, crs_note;  // crs_note: "transformed from X" or "no CRS: taken as the points'"
  std::size_t features = 0, lines = 0, lines_2d = 0, points = 0;
  std::size_t dropped = 0;            // empty geometries, lines of fewer than 2 distinct points (rings: 3)
  std::vector<std::string> warnings;  // one line each, naming the feature
};

// Throws Error naming the file (and layer, feature number) when OGR cannot open it, no layer holds lines
// (polygons), a feature holds another geometry type, a coordinate is not finite, or no line is left.
std::vector<ConstraintLine> read_breaklines(const std::string& path, const std::string& target_crs,
                                            ConstraintFileReport* report = nullptr);
std::vector<ConstraintLine> read_boundary(const std::string& path, const std::string& target_crs,
                                          ConstraintFileReport* report = nullptr);

}  // namespace tinopt
