// tinopt triangulate INPUT... -o OUT.{ply,obj,off,xml,gpkg,shp,fgb,geojson}
#include <chrono>
#include <cstdio>

#include "io/atomic_file.h"
#include "commands.h"
#include "crs/crs.h"
#include "triangulate/delaunay.h"
#include "crs/frame.h"
#include "options.h"
#include "io/point_reader.h"
#include "pipeline/stages.h"
#include "io/tin_io.h"

namespace tinopt::cli {
namespace {

struct TriangulateArgs {
  std::vector<std::string> inputs;
  std::string output, t_srs;  // --t_srs: output CRS
  PointArgs points;
  bool ascii = false;
  bool overwrite = false;
  bool quiet = false;
};

void run_triangulate(const TriangulateArgs& a) {
  const auto t0 = std::chrono::steady_clock::now();
  tin_format_from_path(a.output);  // fail on a bad extension before reading anything
  check_output_path(a.output, a.overwrite);
  const PointReadOptions read_options = to_read_options(a.points);
  const std::string target_crs = a.t_srs.empty() ? std::string() : crs_from_user_input(a.t_srs);
  const TriangulateOptions tri_options = to_triangulate_options(a.points);

  std::unique_ptr<TerminalProgress> bar;
  // z is left alone: the 2D (constrained) Delaunay triangulation does not look at it.
  PointsTin points = points_to_tin(a.inputs, read_options, tri_options, {.scale_z = false}, terminal_hooks(a.quiet, bar),
                                   a.points.constraints, kTriangulateMemory);
  const TriangulateResult& result = points.triangulation;
  const Tin tin = tin_for_output(points, std::move(points.triangulation.tin), target_crs);
  write_tin(tin, a.output, {.ascii = a.ascii, .overwrite = a.overwrite, .source = source_lines(points)});
  if (!a.quiet) {
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::fprintf(stderr, "tinopt: %zu points read from %zu file(s), %zu duplicates merged (%s); ", points.read.points,
                 points.read.files.size(), result.duplicates_merged, a.points.duplicates.c_str());
    std::fprintf(stderr, "TIN of %zu vertices, %zu triangles written to %s in %.2f s\n", tin.vertices.size(),
                 tin.triangles.size(), a.output.c_str(), s);
  }
}

}  // namespace

void add_triangulate_command(CLI::App& app) {
  auto args = std::make_shared<TriangulateArgs>();
  CLI::App* cmd = app.add_subcommand("triangulate", "Delaunay TIN of elevation points");
  cmd->add_option("inputs", args->inputs,
                  "Point files (.xyz .txt .csv .pts .las; rasters .tif .asc .img ...; point layers .shp .gpkg ...)")
      ->required();
  cmd->add_option("-o,--output", args->output, tin_output_help())->required();
  add_point_options(cmd, args->points);
  cmd->add_option("--t_srs", args->t_srs, "Write the TIN in this CRS (the input's by default)");
  cmd->add_flag("--ascii", args->ascii, "Write ASCII PLY instead of binary");
  cmd->add_flag("--overwrite", args->overwrite, "Replace an existing output file");
  cmd->add_flag("-q,--quiet", args->quiet, "No progress or summary on stderr");
  cmd->callback([args] { run_triangulate(*args); });
}

}  // namespace tinopt::cli
