// Small GDAL helpers shared by the crs/ and io/ layers (the only layers that may include GDAL).
#pragma once
#include <string>

namespace tinopt {

// Registers the GDAL/OGR drivers once per process (thread-safe).
void gdal_register_once();

// While alive, GDAL errors and warnings are not printed on stderr; the readers throw Error instead,
// with the text of the last GDAL error (last_message()) appended where it helps.
class GdalQuiet {
 public:
  GdalQuiet();
  ~GdalQuiet();
  GdalQuiet(const GdalQuiet&) = delete;
  GdalQuiet& operator=(const GdalQuiet&) = delete;
  // The last GDAL error message, or "" (prefixed with ": " when not empty, ready to append).
  static std::string last_message();
};

}  // namespace tinopt
