// tinopt contour TIN -o OUT [-i INTERVAL | --levels z1,z2,...] ...  (gdal_contour's conventions)
#include <chrono>
#include <cmath>
#include <cstdio>

#include "commands.h"
#include "contour/contour.h"
#include "pipeline/contour_frame.h"
#include "options.h"
#include "crs/crs.h"
#include "core/error.h"
#include "io/tin_io.h"
#include "io/vector_writer.h"

namespace tinopt::cli {
namespace {

struct ContourCommandArgs {
  std::string input, output, driver, crs, t_srs;
  ContourArgs contours;
  bool overwrite = false, quiet = false;
};

void run_contour(const ContourCommandArgs& a) {
  const auto t0 = std::chrono::steady_clock::now();
  const ContourLevels spec = to_contour_levels(a.contours, true);
  ContourWriteOptions wo = to_contour_write_options(a.contours);
  wo.vector.driver = a.driver;
  wo.vector.overwrite = a.overwrite;
  if (!a.crs.empty() && !a.t_srs.empty()) throw Error("--crs and --t_srs: give one (assign, or transform to)");
  if (!a.crs.empty()) wo.vector.crs = crs_from_user_input(a.crs);
  const std::string target = a.t_srs.empty() ? std::string() : crs_from_user_input(a.t_srs);
  if (!target.empty()) wo.vector.crs = target;
  check_vector_output(a.output, wo.vector);  // fail before reading a large TIN

  const Tin tin = read_tin(a.input);
  if (!target.empty() && tin.crs.empty()) throw Error(a.input + ": --t_srs needs the TIN's CRS, and it has none");
  if (wo.vector.crs.empty()) wo.vector.crs = tin.crs;
  const auto [zmin, zmax] = height_range(tin);
  const std::vector<double> levels = contour_levels(zmin, zmax, spec);
  std::vector<ContourLine> lines;
  {
    // Lon/lat TINs are contoured in their metric frame, so the curves match those of the projected data.
    TerminalProgress bar("Contouring", a.quiet);
    std::string note;
    lines = contour_tin(tin, levels, a.contours.simplify, &note, bar.fn(), target);
    bar.finish();
    if (!a.quiet && !note.empty()) std::fprintf(stderr, "tinopt: %s\n", note.c_str());
  }
  if (!levels.empty()) wo.first_level_number = contour_level_number(levels.front(), spec);
  write_contours(lines, a.output, wo);
  if (!a.quiet) {
    const CurveStats c = curve_stats(lines, wo.vector.crs);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::fprintf(stderr,
                 "tinopt: %zu levels (z %.6g .. %.6g), %zu lines (%zu closed), %zu vertices, length %.6g m "
                 "written to %s in %.2f s\n",
                 levels.size(), levels.empty() ? 0.0 : levels.front(), levels.empty() ? 0.0 : levels.back(),
                 c.features, c.closed, c.vertices, c.length_m, a.output.c_str(), s);
  }
}

}  // namespace

void add_contour_command(CLI::App& app) {
  auto args = std::make_shared<ContourCommandArgs>();
  CLI::App* cmd = app.add_subcommand("contour", "Contour lines of a TIN as an OGR vector layer");
  cmd->add_option("tin", args->input, "TIN file (" + tin_extensions(true) + ")")->required();
  cmd->add_option("-o,--output", args->output, "Output (" + vector_extensions(" ", " ") + ")")->required();
  add_contour_options(cmd, args->contours);
  cmd->add_option("-f,--format", args->driver, "OGR format (" + vector_drivers(", ", ", ") + ")");
  cmd->add_option("--crs", args->crs, "Assign this CRS to the output (EPSG:n, WKT, ...); default: the TIN's");
  cmd->add_option("--t_srs", args->t_srs, "Transform the curves to this CRS");
  cmd->add_flag("--overwrite", args->overwrite, "Replace an existing output (and its sidecar files)");
  cmd->add_flag("-q,--quiet", args->quiet, "No progress or summary on stderr");
  cmd->callback([args] { run_contour(*args); });
}

}  // namespace tinopt::cli
