#include "crs/gdal_util.h"

#include <mutex>

#include <cpl_error.h>
#include <gdal.h>

namespace tinopt {

void gdal_register_once() {
  static std::once_flag once;
  std::call_once(once, [] { GDALAllRegister(); });
}

GdalQuiet::GdalQuiet() {
  CPLPushErrorHandler(CPLQuietErrorHandler);
  CPLErrorReset();
}

GdalQuiet::~GdalQuiet() { CPLPopErrorHandler(); }

std::string GdalQuiet::last_message() {
  const char* m = CPLGetLastErrorMsg();
  return m && *m ? std::string(": ") + m : std::string();
}

}  // namespace tinopt
