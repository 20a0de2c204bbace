// The time written into outputs that record one (LandXML date/time, GeoPackage last_change, the DBF header):
// SOURCE_DATE_EPOCH when set (the reproducible-builds convention), else 1970-01-01, so that the same
// input and seed give the same bytes by default.
#pragma once
#include <cstdlib>
#include <ctime>
#include <string>

namespace tinopt {

inline std::time_t output_time() {
  const char* epoch = std::getenv("SOURCE_DATE_EPOCH");
  return epoch ? static_cast<std::time_t>(std::strtoll(epoch, nullptr, 10)) : 0;
}

// output_time() in UTC, formatted by strftime.
inline std::string output_time_text(const char* format) {
  const std::time_t t = output_time();
  std::tm tm{};
  gmtime_r(&t, &tm);
  char text[64];
  std::strftime(text, sizeof text, format, &tm);
  return text;
}

}  // namespace tinopt
