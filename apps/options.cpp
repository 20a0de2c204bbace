#include "options.h"

#include <unistd.h>

#include <cstdio>
#include <numbers>
#include <sstream>

#include "crs/crs.h"
#include "core/error.h"
#include "core/number_list.h"
#include "io/las_reader.h"

namespace tinopt::cli {

void add_point_options(CLI::App* cmd, PointArgs& a) {
  cmd->add_option("--duplicates", a.duplicates, "Points with the same XY: first|min|max|mean|error")
      ->check(CLI::IsMember({"first", "min", "max", "mean", "error"}))
      ->capture_default_str();
  cmd->add_option("--columns", a.columns, "1-based columns of x,y,z in text files, e.g. 2,3,4");
  cmd->add_option("--classes", a.classes, "LAS: keep only these classes, e.g. 2,9 (default: all)");
  cmd->add_option("--returns", a.returns, "LAS: which returns to keep: all|first|last")
      ->check(CLI::IsMember({"all", "first", "last"}))
      ->capture_default_str();
  cmd->add_flag("--keep-withheld", a.keep_withheld, "LAS: keep points flagged withheld (dropped by default)");
  cmd->add_flag("--keep-noise", a.keep_noise, "LAS: keep noise points, classes 7 and 18 (dropped by default)");
  cmd->add_option("--crs", a.crs, "CRS of the inputs, replacing what the files say (EPSG:25832, WKT, PROJ)");
  cmd->add_option("--band", a.band, "Rasters: the band holding the heights")->capture_default_str();
  cmd->add_option("--stride", a.stride, "Rasters: keep every Kth pixel in both directions")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--z-field", a.z_field, "Vector layers: numeric attribute holding the height");
  cmd->add_option("--layer", a.layer, "Vector datasets: the layer to read (default: the first point layer)");
}

PointReadOptions to_read_options(const PointArgs& a) {
  PointReadOptions o;
  if (!a.columns.empty()) o.text.columns = parse_column_list(a.columns);
  if (!a.classes.empty()) o.las.classes = parse_class_list(a.classes);
  o.las.returns = a.returns == "first" ? LasReturns::first : a.returns == "last" ? LasReturns::last : LasReturns::all;
  o.las.keep_withheld = a.keep_withheld;
  o.las.keep_noise = a.keep_noise;
  o.crs = a.crs;
  o.raster = {.band = a.band, .stride = a.stride};
  o.vector = {.z_field = a.z_field, .layer = a.layer};
  return o;
}

TriangulateOptions to_triangulate_options(const PointArgs& a) {
  TriangulateOptions o;
  o.duplicates = parse_duplicate_policy(a.duplicates);
  return o;
}

void add_optimize_options(CLI::App* cmd, OptimizeArgs& a, bool allow_general) {
  cmd->add_option("--strategy", a.strategy, "anneal | greedy | none | randomize")
      ->check(CLI::IsMember({"anneal", "greedy", "none", "randomize"}))
      ->capture_default_str();
  cmd->add_option("--energy", a.energy, "c: [l(1-cos a)]^(1/g) | alpha: [l a]^(1/g) | curvature (Dyn et al.)")
      ->check(CLI::IsMember({"c", "alpha", "curvature"}))
      ->capture_default_str();
  cmd->add_option("--gamma", a.gamma, "Bias exponent gamma >= 1")->capture_default_str();
  cmd->add_option("--max-dihedral", a.max_dihedral_deg, "No swap may create a dihedral angle above this (degrees)")
      ->capture_default_str();
  cmd->add_option("--min-thickness", a.min_thickness,
                  "No swap may create a triangle whose height is below this fraction of its longest edge "
                  "(0: the paper's rules only)")
      ->capture_default_str();
  if (allow_general) cmd->add_flag("--general", a.general, "A general 3D mesh: no upward-facing rule");
  cmd->add_option("--seed", a.seed, "Random seed (same seed, same output bytes)")->capture_default_str();
  cmd->add_option("--schedule", a.schedule, "Annealing schedule: adaptive | paper")
      ->check(CLI::IsMember({"adaptive", "paper"}))
      ->capture_default_str();
  cmd->add_option("--t0-factor", a.t0_factor,
                  "First temperature scale; paper: T0 = -factor * min dF (default 2), adaptive: a multiple of the "
                  "calibrated T0 (default 1)");
  cmd->add_option("--sweeps-per-level", a.sweeps_per_level,
                  "Visits of every edge per temperature (default: paper 5, adaptive 2)");
  cmd->add_option("--cooling", a.cooling, "T <- cooling * T after each level")->capture_default_str();
  cmd->add_option("--max-levels", a.max_levels, "Safety cap on temperature levels")->capture_default_str();
  cmd->add_option("--threads", a.threads,
                  "Optimise large TINs (>= 50 k edges) in this many parts on as many threads; 1 or 2 "
                  "(the output depends on it, not on the machine)")
      ->check(CLI::Range(1, 2))
      ->capture_default_str();
  cmd->add_option("--chains", a.chains,
                  "Independent annealing runs; the lowest F is kept (default: 4 up to 100 k triangles, fewer "
                  "above, 1 from 400 k)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--swaps", a.swaps, "randomize: number of random allowed swaps")->capture_default_str();
}

OptimizeOptions to_optimize_options(const OptimizeArgs& a) {
  OptimizeOptions o;
  o.strategy = a.strategy == "anneal"   ? Strategy::Anneal
               : a.strategy == "greedy" ? Strategy::Greedy
               : a.strategy == "none"   ? Strategy::None
                                        : Strategy::Randomize;
  o.energy.kind = a.energy == "c" ? EnergyKind::Cosine : a.energy == "alpha" ? EnergyKind::Angle : EnergyKind::Curvature;
  o.energy.gamma = a.gamma;
  o.rules.max_dihedral = a.max_dihedral_deg * std::numbers::pi / 180;
  o.rules.terrain = !a.general;
  o.rules.min_thickness = a.min_thickness;
  o.seed = a.seed;
  o.schedule = a.schedule == "paper" ? Schedule::Paper : Schedule::Adaptive;
  o.t0_factor = a.t0_factor;
  o.sweeps_per_level = a.sweeps_per_level;
  o.cooling = a.cooling;
  o.max_levels = a.max_levels;
  o.random_swaps = a.swaps;
  o.threads = a.threads;
  o.chains = a.chains;
  return o;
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
  cmd->add_option("--offset", a.offset, "Base of the interval levels")->capture_default_str();
  cmd->add_option("--levels", a.levels, "Fixed levels z1,z2,... instead of an interval");
  cmd->add_option("-a,--attribute", a.elev, "Name of the height field")->capture_default_str();
  cmd->add_flag("--3d", a.three_d, "LINESTRING Z (the height also in the coordinates)");
  cmd->add_option("--index-every", a.index_every, "INDEX field: 1 where the level number k % N == 0");
  cmd->add_option("--simplify", a.simplify, "Topology-preserving simplification tolerance (XY units)");
}

ContourLevels to_contour_levels(const ContourArgs& a, bool require_levels) {
  ContourLevels spec;
  if (!a.levels.empty()) {
    spec.fixed = parse_levels(a.levels);
  } else if (std::isnan(a.interval)) {
    if (require_levels) throw Error("give a contour interval (-i) or fixed levels (--levels)");
  } else if (!(a.interval > 0) || !std::isfinite(a.interval)) {
    throw Error("-i: the contour interval must be positive");
  } else {
    spec.interval = a.interval;
  }
  spec.offset = a.offset;
  if (a.index_every < 0) throw Error("--index-every: must be positive");
  if (a.simplify < 0 || !std::isfinite(a.simplify)) throw Error("--simplify: the tolerance must be positive");
  return spec;
}

ContourWriteOptions to_contour_write_options(const ContourArgs& a) {
  ContourWriteOptions wo;
  wo.elev_field = a.elev;
  wo.three_d = a.three_d;
  wo.index_every = a.index_every;
  return wo;
}

}  // namespace tinopt::cli
