// Reads points from any supported source, chosen by extension, and says what it found.
#pragma once
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "io/las_reader.h"
#include "io/ogr_reader.h"
#include "core/point_cloud.h"
#include "core/progress.h"
#include "io/raster_reader.h"
#include "io/text_reader.h"

namespace tinopt {

struct PointReadOptions {
  TextReadOptions text;
  LasReadOptions las;
  RasterReadOptions raster;        // GDAL rasters (DEMs)
  VectorPointReadOptions vector;   // OGR point layers
  // Readers for LAS, GDAL rasters and OGR point layers add their option structs here.
  std::string crs;  // --crs: assigns or overrides the CRS of every input (any SetFromUserInput string)
};

struct InputFileReport {
  std::string path;
  std::string format;  // "text", "las", "raster", "vector"
  std::size_t records = 0;  // records / pixels / features seen
  std::size_t points = 0;   // points kept
  std::map<std::string, std::size_t> dropped;  // why points were not kept -> how many ("class", "nodata", ...)
  std::string crs;
  std::vector<std::string> warnings;  // problems that did not stop the read (e.g. an unreadable CRS record)
};

struct PointReadReport {
  std::vector<InputFileReport> files;
  std::size_t points = 0;
};

// Reads and concatenates every file. Throws Error naming the file for an unknown extension, unreadable
// file or bad record, and when the files disagree on their CRS.
PointCloud read_points(const std::vector<std::string>& paths, const PointReadOptions& options,
                       PointReadReport* report = nullptr, const ProgressFn& progress = {});

// The same, one file at a time: `sink` gets each file's points (with its CRS, after --crs) and its report
// entry as soon as it is read, `last` true. With `in_runs`, text and LAS/LAZ files come in runs of about
// kPointRun points as they are read (rasters and OGR layers still whole), so a caller that spills them (tiles
// plan) holds a run, not a file: `last` is then false on all but a file's final run, and only the final run's
// report entry is complete (before it: the path and the format).
using PointFileSink =
    std::function<void(std::size_t file_index, PointCloud&& cloud, const InputFileReport& file, bool last)>;
void for_each_point_file(const std::vector<std::string>& paths, const PointReadOptions& options,
                         const PointFileSink& sink, PointReadReport* report = nullptr, const ProgressFn& progress = {},
                         bool in_runs = false);

}  // namespace tinopt
