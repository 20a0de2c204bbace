// TIN files: PLY (binary little-endian or ASCII), Wavefront OBJ, OFF and LandXML, chosen by extension;
// OGR polygon layers (one polygon per triangle) as a write-only kind.
#pragma once
#include <iosfwd>
#include <string>
#include <string_view>

#include "core/enum_table.h"
#include "core/constraints.h"
#include "core/tin.h"

namespace tinopt {

// How a TIN file is read and written.
enum class TinFormat { Ply, Obj, Off, LandXml, OgrPolygons };

// The TIN files tinopt writes: `run --tin-format` takes the names, triangulate/optimize -o and read_tin
// the extensions, and the CLI's help lists them from here.
struct TinFileFormat {
  const char* name;         // --tin-format
  const char* extension;    // with its dot, lower case
  TinFormat format;
  const char* description;
  const char* crs;          // where the CRS goes
  bool attributes;          // per-triangle SLOPE_DEG and ASPECT_DEG fields
  bool readable;            // read_tin takes it (OGR polygon layers are output only)
};
inline constexpr auto kTinFormats = name_table<TinFileFormat>(
    "TIN format",
    {{"ply", ".ply", TinFormat::Ply, "PLY, binary little-endian (--ascii: ASCII)", "comment crs WKT", false, true},
     {"obj", ".obj", TinFormat::Obj, "Wavefront OBJ", "# crs WKT comment", false, true},
     {"off", ".off", TinFormat::Off, "OFF (ASCII)", "# crs WKT comment", false, true},
     {"xml", ".xml", TinFormat::LandXml, "LandXML 1.2 surface", "CoordinateSystem ogcWktCode", false, true},
     {"gpkg", ".gpkg", TinFormat::OgrPolygons, "GeoPackage polygons", "the layer's", true, false},
     {"shp", ".shp", TinFormat::OgrPolygons, "ESRI Shapefile polygons", ".prj sidecar", true, false},
     {"fgb", ".fgb", TinFormat::OgrPolygons, "FlatGeobuf polygons", "the layer's", true, false},
     {"geojson", ".geojson", TinFormat::OgrPolygons, "GeoJSON polygons", "the layer's", true, false}});

// The row for a path's extension (case-insensitive); throws Error naming the path and the extensions.
const TinFileFormat& tin_file_format(const std::string& path);
// Its TinFormat.
TinFormat tin_format_from_path(const std::string& path);
// ".ply, .obj, .off or .xml" (readable: true) or ".gpkg, .shp, .fgb or .geojson" (false).
std::string tin_extensions(bool readable, std::string_view sep = ", ", std::string_view last = " or ");

struct TinWriteOptions {
  bool ascii = false;      // PLY only: ASCII instead of binary little-endian
  bool overwrite = false;  // replace an existing file
  std::string name = {};   // LandXML surface name; empty = the output file's stem ("TIN" for a stream)
  SourceLines source = {};  // LandXML: breaklines and the surface's boundary in <SourceData>; other formats: unused
};

// Writes atomically (temporary file + rename). The CRS, when known, goes into a PLY comment / OBJ and
// OFF '#' comment line so it survives a round trip through tinopt.
void write_tin(const Tin& tin, const std::string& path, const TinWriteOptions& options = {});
// The stream overload throws Error for OgrPolygons (GDAL writes those to a path).
void write_tin(const Tin& tin, std::ostream& out, TinFormat format, const TinWriteOptions& options = {});

// Reads vertices and faces (polygons with more than three corners are rejected with a clear error),
// then builds the neighbour table. Errors name the file and the line (ASCII) or byte offset (binary).
// OgrPolygons cannot be read: Error "write-only format".
Tin read_tin(const std::string& path);
Tin read_tin(std::istream& in, TinFormat format, const std::string& name);

}  // namespace tinopt
