#include "options.h"

#include <unistd.h>

#include <cstdio>
#include <numbers>
#include <sstream>

#include "crs/crs.h"
#include "core/error.h"
#include "core/number_list.h"
#include "io/las_reader.h"
#include "optimize/regions.h"

namespace tinopt::cli {

std::string tin_output_help() {
  return "Output TIN (" + tin_extensions(true) + " LandXML; " + tin_extensions(false, " ", " ") +
         ": one polygon per triangle)";
}

void add_point_options(CLI::App* cmd, PointArgs& a) {
  cmd->add_option("--duplicates", a.duplicates, "Points with the same XY: " + kDuplicatePolicies.list("|", "|"))
      ->check(choices(kDuplicatePolicies))
      ->capture_default_str();
  cmd->add_option("--columns", a.columns, "1-based columns of x,y,z in text files, e.g. 2,3,4");
  cmd->add_option("--classes", a.classes, "LAS: keep only these classes, e.g. 2,9 (default: all)");
  cmd->add_option("--returns", a.returns, "LAS: which returns to keep: " + kLasReturns.list("|", "|"))
      ->check(choices(kLasReturns))
      ->capture_default_str();
  cmd->add_flag("--keep-withheld", a.read.las.keep_withheld, "LAS: keep points flagged withheld (dropped by default)");
  cmd->add_flag("--keep-noise", a.read.las.keep_noise, "LAS: keep noise points, classes 7 and 18 (dropped by default)");
  cmd->add_option("--crs", a.read.crs, "CRS of the inputs, replacing what the files say (EPSG:25832, WKT, PROJ)");
  cmd->add_option("--band", a.read.raster.band, "Rasters: the band holding the heights")->capture_default_str();
  cmd->add_option("--stride", a.read.raster.stride, "Rasters: keep every Kth pixel in both directions")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_flag("--raster-hull{false}", a.read.raster.outline,
                "Rasters: triangulate the convex hull of the valid pixels (default: clip to their outline in the grid)");
  cmd->add_option("--z-field", a.read.vector.z_field, "Vector layers: numeric attribute holding the height");
  cmd->add_option("--layer", a.read.vector.layer, "Vector datasets: the layer to read (default: the first point layer)");
  cmd->add_option("--breaklines", a.constraints.breaklines,
                  "Line layer whose segments become TIN edges (3D: with their heights; 2D: draped); repeatable")
      ->expected(1)
      ->allow_extra_args(false)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  cmd->add_option("--boundary", a.constraints.boundary,
                  "Polygon layer: the TIN is clipped to it, its holes are voids; points outside are dropped")
      ->expected(1)
      ->allow_extra_args(false)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  cmd->add_option("--max-edge", a.triangulate.max_edge,
                  "Remove triangles with an edge longer than this (XY units; 0: none), so bays and voids open up")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->add_option("--sliver-ratio", a.triangulate.sliver_ratio,
                  "Remove hull triangles whose height is below this fraction of their boundary edge (0: keep the convex hull)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
}

PointReadOptions to_read_options(const PointArgs& a) {
  PointReadOptions o = a.read;
  if (!a.columns.empty()) o.text.columns = parse_column_list(a.columns);
  if (!a.classes.empty()) o.las.classes = parse_class_list(a.classes);
  o.las.returns = parse<LasReturns>(a.returns);
  return o;
}

TriangulateOptions to_triangulate_options(const PointArgs& a) {
  TriangulateOptions o = a.triangulate;
  o.duplicates = parse<DuplicatePolicy>(a.duplicates);
  return o;
}

namespace {

// "c: [l(1-cos a)]^(1/g) | alpha: ..." from the table's names and words.
template <class Table>
std::string described(const Table& table) {
  std::vector<std::string> v;
  for (const auto& row : table.rows) v.push_back(std::string(row.name) + (*row.words ? ": " : "") + row.words);
  return join(v, " | ", " | ");
}

}  // namespace

void add_optimize_options(CLI::App* cmd, OptimizeArgs& a, bool allow_general) {
  OptimizeOptions& o = a.options;
  OptimizeOptions paper, adaptive;
  paper.schedule = Schedule::Paper;
  adaptive.schedule = Schedule::Adaptive;
  auto num = [](double v) {
    std::ostringstream s;
    s << v;
    return s.str();
  };
  cmd->add_option("--strategy", a.strategy, kStrategies.list(" | ", " | "))
      ->check(choices(kStrategies))
      ->capture_default_str();
  cmd->add_option("--energy", a.energy, described(kEnergyKinds))->check(choices(kEnergyKinds))->capture_default_str();
  cmd->add_option("--gamma", o.energy.gamma, "Bias exponent gamma >= 1")->capture_default_str();
  cmd->add_option("--max-dihedral", a.max_dihedral_deg, "No swap may create a dihedral angle above this (degrees)")
      ->capture_default_str();
  cmd->add_option("--min-thickness", o.rules.min_thickness,
                  "No swap may create a triangle whose height is below this fraction of its longest edge "
                  "(0: the paper's rules only)")
      ->capture_default_str();
  if (allow_general) cmd->add_flag("--general", a.general, "A general 3D mesh: no upward-facing rule");
  cmd->add_option("--seed", o.seed, "Random seed (same seed, same output bytes)")->capture_default_str();
  cmd->add_option("--schedule", a.schedule, "Annealing schedule: " + kSchedules.list(" | ", " | "))
      ->check(choices(kSchedules))
      ->capture_default_str();
  cmd->add_option("--t0-factor", o.t0_factor,
                  "First temperature scale; paper: T0 = -factor * min dF (default " + num(effective_t0_factor(paper)) +
                      "), adaptive: a multiple of the calibrated T0 (default: chains alternate " + num(kHotStart) +
                      " and " + num(kColdStart) + ", the lowest F is kept; one chain: the start a pilot on a few windows "
                      "finds better, hot being " + num(kPilotHotStart) + " there, or greedy descent where annealing does no better)");
  cmd->add_option("--sweeps-per-level", o.sweeps_per_level,
                  "Visits of every edge per temperature (default: paper " + num(effective_sweeps_per_level(paper)) +
                      ", adaptive " + num(effective_sweeps_per_level(adaptive)) + ")");
  cmd->add_option("--cooling", o.cooling, "T <- cooling * T after each level")->capture_default_str();
  cmd->add_option("--max-levels", o.max_levels, "Safety cap on temperature levels")->capture_default_str();
  cmd->add_option("--threads", o.threads,
                  "Optimise large TINs (>= " + num(kParallelEdges / 1000.0) +
                      " k edges) in this many parts on as many threads; 1 or 2 "
                      "(the output depends on it, not on the machine)")
      ->check(CLI::Range(1, 2))
      ->capture_default_str();
  cmd->add_option("--chains", o.chains,
                  "Independent annealing runs; the lowest F is kept (default: 4 up to 100 k triangles, fewer "
                  "above, 1 above 200 k)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--swaps", a.swaps, "randomize: number of random allowed swaps")->capture_default_str();
}

OptimizeOptions to_optimize_options(const OptimizeArgs& a) {
  OptimizeOptions o = a.options;
  o.strategy = parse<Strategy>(a.strategy);
  o.energy.kind = parse<EnergyKind>(a.energy);
  o.schedule = parse<Schedule>(a.schedule);
  o.rules.max_dihedral = a.max_dihedral_deg * std::numbers::pi / 180;
  o.rules.terrain = !a.general;
  o.random_swaps = a.swaps;
  return o;
}

StageHooks terminal_hooks(bool quiet, std::unique_ptr<TerminalProgress>& bar) {
  StageHooks hooks;
  hooks.warning = [](const std::string& s) { std::fprintf(stderr, "tinopt: warning: %s\n", s.c_str()); };
  if (quiet) return hooks;
  hooks.message = [](const std::string& s) { std::fprintf(stderr, "tinopt: %s\n", s.c_str()); };
  hooks.progress = [&bar](const std::string& label) {
    bar = std::make_unique<TerminalProgress>(label);
    return bar->fn();
  };
  hooks.step_done = [&bar] { bar.reset(); };
  return hooks;
}

LevelFn level_display(bool quiet) {
  if (quiet || !isatty(STDERR_FILENO)) return {};
  return [](const LevelLog& l) {
    std::fprintf(stderr, "\rlevel %4d  T %-10.4g swaps %-9zu F %-14.8g", l.level, l.temperature, l.swaps, l.energy);
    std::fflush(stderr);
  };
}

namespace {

std::vector<double> parse_levels(const std::string& text) {
  return parse_number_list(text, "--levels", 0, "z1,z2,...");
}

}  // namespace

void add_contour_options(CLI::App* cmd, ContourArgs& a) {
  cmd->add_option("-i,--interval", a.interval, "Distance between levels: offset + k * interval");
  cmd->add_option("--offset", a.spec.offset, "Base of the interval levels")->capture_default_str();
  cmd->add_option("--levels", a.levels, "Fixed levels z1,z2,... instead of an interval");
  cmd->add_option("-a,--attribute", a.write.elev_field, "Name of the height field")->capture_default_str();
  cmd->add_flag("--3d", a.write.three_d, "LINESTRING Z (the height also in the coordinates)");
  cmd->add_option("--index-every", a.write.index_every, "INDEX field: 1 where the level number k % N == 0");
  cmd->add_option("--simplify", a.simplify, "Topology-preserving simplification tolerance (XY units)");
}

ContourLevels to_contour_levels(const ContourArgs& a, bool require_levels) {
  ContourLevels spec = a.spec;
  if (!a.levels.empty()) {
    spec.fixed = parse_levels(a.levels);
  } else if (std::isnan(a.interval)) {
    if (require_levels) throw Error("give a contour interval (-i) or fixed levels (--levels)");
  } else if (!(a.interval > 0) || !std::isfinite(a.interval)) {
    throw Error("-i: the contour interval must be positive");
  } else {
    spec.interval = a.interval;
  }
  if (a.write.index_every < 0) throw Error("--index-every: must be positive");
  if (a.simplify < 0 || !std::isfinite(a.simplify)) throw Error("--simplify: the tolerance must be positive");
  return spec;
}

ContourWriteOptions to_contour_write_options(const ContourArgs& a) { return a.write; }

void add_run_options(CLI::App* cmd, RunArgs& a) {
  add_point_options(cmd, a.points);
  add_optimize_options(cmd, a.optimize, false);
  add_contour_options(cmd, a.contours);
  cmd->add_option("--t_srs", a.run.t_srs, "Write every output in this CRS (the input's by default)");
  cmd->add_option("--tin-format", a.run.tin_format, "TIN files: " + kTinFormats.list(" | ", " | "))
      ->check(choices(kTinFormats))
      ->capture_default_str();
  cmd->add_option("--contour-format", a.run.contour_format, "Contour files: " + kVectorFormats.list(" | ", " | "))
      ->check(choices(kVectorFormats))
      ->capture_default_str();
  cmd->add_option("--image-size", a.run.image_px, "Longest side of each picture in report.html (pixels)")
      ->check(CLI::Range(64, 8192))
      ->capture_default_str();
  cmd->add_flag("--no-html", a.no_html, "Skip report.html and its pictures");
}

RunOptions to_run_options(const RunArgs& a) {
  RunOptions o = a.run;
  o.read = to_read_options(a.points);
  o.triangulate = to_triangulate_options(a.points);
  o.constraints = a.points.constraints;
  o.optimize = to_optimize_options(a.optimize);
  o.levels = to_contour_levels(a.contours, false);
  o.simplify = a.contours.simplify;
  o.contour_write = to_contour_write_options(a.contours);
  o.html = !a.no_html;
  return o;
}

void print_run_summary(const RunResult& r, const std::string& outdir, bool levels_shown) {
  if (levels_shown && r.report["optimize"]["levels"].get<int>() > 0) std::fputc('\n', stderr);
  const auto& opt = r.report["optimize"];
  const auto& c = r.report["contours"];
  // A merge's optimisation time is the tiles', summed over processes that may have run side by side.
  const bool tiled = r.report.contains("tiles");
  std::fprintf(stderr, "tinopt: %zu points, %zu triangles; F^%s %.6g -> %.6g (%+.1f %%) in %.2f s%s\n",
               r.report["input"]["points_read"].get<std::size_t>(), opt["faces"].get<std::size_t>(),
               opt["energy"].get<std::string>().c_str(), opt["F_before"].get<double>(), opt["F_after"].get<double>(),
               opt["F_before"].get<double>() != 0
                   ? 100 * (opt["F_after"].get<double>() / opt["F_before"].get<double>() - 1)
                   : 0.0,
               opt["seconds"].get<double>(), tiled ? " (the tiles' and the seam pass's, summed)" : "");
  if (opt.contains("pilot") && opt["pilot"].is_object()) {
    const std::string start = opt["pilot"]["start"].get<std::string>();
    const int windows = opt["pilot"]["windows"].get<int>();
    if (start == to_string(PilotStart::Greedy))
      std::fprintf(stderr, "tinopt: greedy descent instead of annealing, which did no better on %d windows (a pilot chose it)\n", windows);
    else
      std::fprintf(stderr, "tinopt: one annealing chain, %s start (a pilot on %d windows chose it)\n", start.c_str(), windows);
  }
  if (opt.contains("greedy_candidate") && opt["greedy_candidate"].is_object() && opt["greedy_candidate"]["kept"] == true)
    std::fprintf(stderr, "tinopt: greedy descent kept: its F was lower than that of all %d annealing chains\n",
                 opt["chains"].get<int>());
  std::fprintf(stderr, "tinopt: %zu contour levels; %zu lines (Delaunay), %zu lines (optimised)\n",
               c["levels"].get<std::size_t>(), c["delaunay"]["features"].get<std::size_t>(),
               c["optimized"]["features"].get<std::size_t>());
  std::fprintf(stderr, "tinopt: %zu files written to %s in %.2f s\n", r.files.size(), outdir.c_str(),
               r.report["timings"]["total"].get<double>());
  if (!r.report_html.empty()) std::printf("%s\n", r.report_html.c_str());
}

}  // namespace tinopt::cli
