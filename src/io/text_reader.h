// Reader for XYZ / CSV / PTS text point files.
//
// One point per line; fields separated by space, tab, comma or semicolon (runs of blanks count once);
// '#' starts a comment; blank lines are skipped. An optional header row (the first non-comment line,
// recognised because a field is not a number) names the columns: x/y/z, east/north/height,
// easting/northing/elevation, lon/lat/alt and similar, case-insensitive. Without a header, or with
// columns chosen explicitly, the columns are taken by position. Extra columns are ignored.
// A Leica .pts point-count line (a single integer before the points) is skipped.
#pragma once
#include <array>
#include <string>
#include <string_view>

#include "core/point_cloud.h"
#include "core/progress.h"

namespace tinopt {

struct TextReadOptions {
  // 1-based column numbers of x, y, z; all zero = from the header, else columns 1, 2, 3.
  std::array<int, 3> columns{0, 0, 0};
};

struct TextReadStats {
  std::size_t lines = 0;            // physical lines in the file
  std::size_t points = 0;           // points read
  std::size_t skipped_lines = 0;    // blank, comment, header and .pts count lines
  bool header = false;              // a header row was found
  std::array<int, 3> columns{};     // 1-based columns actually used for x, y, z
};

// Parses text already in memory; `name` is used in error messages ("name:LINE: problem").
PointCloud parse_text_points(std::string_view text, const std::string& name, const TextReadOptions& options,
                             TextReadStats* stats = nullptr);

// Streams a file in large blocks (never the whole file in memory at once beyond the points themselves).
// With `runs`, the points go there in runs as they are read (core/point_cloud.h), and the cloud returned holds
// only the last ones; stats count them all.
PointCloud read_text_points(const std::string& path, const TextReadOptions& options,
                            TextReadStats* stats = nullptr, const ProgressFn& progress = {}, const PointRunFn& runs = {});

// "2,3,4" -> {2,3,4}; throws Error on anything else.
std::array<int, 3> parse_column_list(const std::string& spec);

}  // namespace tinopt
