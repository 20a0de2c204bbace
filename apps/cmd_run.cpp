// tinopt run INPUT... -o OUTDIR: points -> Delaunay and optimised TINs, their height curves, a report.
#include <cstdio>
#include <memory>

#include "commands.h"
#include "options.h"
#include "pipeline/run_pipeline.h"

namespace tinopt::cli {
namespace {

struct RunArgs {
  RunOptions run;  // inputs, output folder, CRS, formats, picture size, overwrite: bound in place
  PointArgs points;
  OptimizeArgs optimize;
  ContourArgs contours;
  bool no_html = false, quiet = false;
};

void run_run(const RunArgs& a) {
  RunOptions o = a.run;
  o.read = to_read_options(a.points);
  o.triangulate = to_triangulate_options(a.points);
  o.constraints = a.points.constraints;
  o.optimize = to_optimize_options(a.optimize);
  o.levels = to_contour_levels(a.contours, false);
  o.simplify = a.contours.simplify;
  o.contour_write = to_contour_write_options(a.contours);
  o.html = !a.no_html;

  std::unique_ptr<TerminalProgress> bar;
  RunHooks hooks;
  static_cast<StageHooks&>(hooks) = terminal_hooks(a.quiet, bar);
  hooks.on_level = level_display(a.quiet);
  const RunResult r = run_pipeline(o, hooks);
  if (a.quiet) return;
  if (hooks.on_level && r.report["optimize"]["levels"].get<int>() > 0) std::fputc('\n', stderr);
  const auto& opt = r.report["optimize"];
  const auto& c = r.report["contours"];
  std::fprintf(stderr, "tinopt: %zu points, %zu triangles; F^%s %.6g -> %.6g (%+.1f %%) in %.2f s\n",
               r.report["input"]["points_read"].get<std::size_t>(), opt["faces"].get<std::size_t>(),
               opt["energy"].get<std::string>().c_str(), opt["F_before"].get<double>(), opt["F_after"].get<double>(),
               opt["F_before"].get<double>() != 0
                   ? 100 * (opt["F_after"].get<double>() / opt["F_before"].get<double>() - 1)
                   : 0.0,
               opt["seconds"].get<double>());
  std::fprintf(stderr, "tinopt: %zu contour levels; %zu lines (Delaunay), %zu lines (optimised)\n",
               c["levels"].get<std::size_t>(), c["delaunay"]["features"].get<std::size_t>(),
               c["optimized"]["features"].get<std::size_t>());
  std::fprintf(stderr, "tinopt: %zu files written to %s in %.2f s\n", r.files.size(), a.run.outdir.c_str(),
               r.report["timings"]["total"].get<double>());
  if (!r.report_html.empty()) std::printf("%s\n", r.report_html.c_str());
}

}  // namespace

void add_run_command(CLI::App& app, int argc, char** argv) {
  auto a = std::make_shared<RunArgs>();
  for (int i = 0; i < argc; ++i) a->run.command_line += (i ? " " : "") + std::string(argv[i]);
  CLI::App* cmd = app.add_subcommand(
      "run", "Points -> Delaunay and optimised TINs, their height curves and a report (report.json, report.html)");
  cmd->add_option("inputs", a->run.inputs, "Point files (text, LAS, rasters, point layers)")->required();
  cmd->add_option("-o,--output", a->run.outdir, "Output folder")->required();
  add_point_options(cmd, a->points);
  add_optimize_options(cmd, a->optimize, false);
  add_contour_options(cmd, a->contours);
  cmd->add_option("--t_srs", a->run.t_srs, "Write every output in this CRS (the input's by default)");
  cmd->add_option("--tin-format", a->run.tin_format, "TIN files: " + kTinFormats.list(" | ", " | "))
      ->check(choices(kTinFormats))
      ->capture_default_str();
  cmd->add_option("--contour-format", a->run.contour_format, "Contour files: " + kVectorFormats.list(" | ", " | "))
      ->check(choices(kVectorFormats))
      ->capture_default_str();
  cmd->add_option("--image-size", a->run.image_px, "Longest side of each picture in report.html (pixels)")
      ->check(CLI::Range(64, 8192))
      ->capture_default_str();
  cmd->add_flag("--no-html", a->no_html, "Skip report.html and its pictures");
  cmd->add_flag("--overwrite", a->run.overwrite, "Write into an output folder that is not empty");
  cmd->add_flag("-q,--quiet", a->quiet, "No progress or summary on stderr");
  cmd->callback([a] { run_run(*a); });
}

}  // namespace tinopt::cli
