// TIN files: PLY (binary little-endian or ASCII), Wavefront OBJ and OFF, chosen by extension.
#pragma once
#include <iosfwd>
#include <string>

#include "tin.h"

namespace tinopt {

enum class TinFormat { Ply, Obj, Off };

// From the extension (.ply, .obj, .off; case-insensitive); throws Error naming the path otherwise.
TinFormat tin_format_from_path(const std::string& path);

struct TinWriteOptions {
  bool ascii = false;      // PLY only: ASCII instead of binary little-endian
  bool overwrite = false;  // replace an existing file
};

// Writes atomically (temporary file + rename). The CRS, when known, goes into a PLY comment / OBJ and
// OFF '#' comment line so it survives a round trip through tinopt.
void write_tin(const Tin& tin, const std::string& path, const TinWriteOptions& options = {});
void write_tin(const Tin& tin, std::ostream& out, TinFormat format, const TinWriteOptions& options = {});

// Reads vertices and faces (polygons with more than three corners are rejected with a clear error),
// then builds the neighbour table. Errors name the file and the line (ASCII) or byte offset (binary).
Tin read_tin(const std::string& path);
Tin read_tin(std::istream& in, TinFormat format, const std::string& name);

}  // namespace tinopt
