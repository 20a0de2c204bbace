// Reads points from any supported source, chosen by extension, and says what it found.
#pragma once
#include <string>
#include <vector>

#include "point_cloud.h"
#include "progress.h"
#include "text_reader.h"

namespace tinopt {

struct PointReadOptions {
  TextReadOptions text;
};

struct InputFileReport {
  std::string path;
  std::string format;  // "text", ...
  std::size_t points = 0;
  std::string crs;
};

struct PointReadReport {
  std::vector<InputFileReport> files;
  std::size_t points = 0;
};

// Reads and concatenates every file. Throws Error naming the file for an unknown extension, unreadable
// file or bad record, and when the files disagree on their CRS.
PointCloud read_points(const std::vector<std::string>& paths, const PointReadOptions& options,
                       PointReadReport* report = nullptr, const ProgressFn& progress = {});

}  // namespace tinopt
