// TIN files: PLY (binary little-endian or ASCII), Wavefront OBJ, OFF and LandXML, chosen by extension;
// OGR polygon layers (one polygon per triangle) as a write-only kind.
#pragma once
#include <iosfwd>
#include <string>

#include "core/tin.h"

namespace tinopt {

enum class TinFormat { Ply, Obj, Off, LandXml, OgrPolygons };

// From the extension (.ply, .obj, .off, .xml = LandXML; .gpkg .shp .fgb .geojson = OGR polygons, write-only;
// case-insensitive); throws Error naming the path otherwise.
TinFormat tin_format_from_path(const std::string& path);

struct TinWriteOptions {
  bool ascii = false;      // PLY only: ASCII instead of binary little-endian
  bool overwrite = false;  // replace an existing file
  std::string name = {};   // LandXML surface name; empty = the output file's stem ("TIN" for a stream)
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
