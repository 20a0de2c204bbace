// `tinopt run`: points -> Delaunay TIN -> optimised TIN -> height curves of both -> report, as one
// library call chaining the stages the single-purpose commands expose one at a time.
#pragma once
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "contour/contour.h"
#include "triangulate/delaunay.h"
#include "optimize/optimize.h"
#include "io/point_reader.h"
#include "pipeline/stages.h"
#include "core/progress.h"
#include "io/vector_writer.h"

namespace tinopt {

struct RunOptions {
  std::vector<std::string> inputs;
  std::string outdir;
  bool overwrite = false;                 // an existing, non-empty outdir needs it
  PointReadOptions read;
  TriangulateOptions triangulate;
  ConstraintFiles constraints;            // breaklines and boundaries; their edges are locked in the optimiser
  OptimizeOptions optimize;
  std::string t_srs;                      // output CRS (any SetFromUserInput text); empty: the input's
  ContourLevels levels;                   // interval 0 and no fixed levels: automatic (20-40 levels)
  double simplify = 0;                    // contour simplification tolerance (0: none)
  ContourWriteOptions contour_write;      // field name, 3D, index contours; its driver/CRS are set here
  // Every format the writers take is offered: names from kTinFormats (io/tin_io.h), kVectorFormats.
  std::string tin_format = "ply";
  std::string contour_format = "shp";
  bool html = true;                       // report.html with its pictures
  int image_px = 900;                     // longest side of each map in the page
  std::string command_line;               // recorded in the report
};

// What the stages say (pipeline/stages.h), and the optimiser's temperature levels.
struct RunHooks : StageHooks {
  LevelFn on_level;
};

struct RunResult {
  nlohmann::json report;            // what report.json holds (docs/report.md)
  std::vector<std::string> files;   // final paths, sorted
  std::string report_html;          // its path, empty without html
};

// Runs the whole job. Every output is staged and moved into outdir only when all succeeded, so an error
// midway leaves no file under a final name. Throws Error for bad options, bad input or failed output.
RunResult run_pipeline(const RunOptions& options, const RunHooks& hooks = {});

}  // namespace tinopt
