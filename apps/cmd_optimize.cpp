// tinopt optimize IN_TIN -o OUT_TIN: swap edges so the TIN follows the sharp features.
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <numbers>

#include "atomic_file.h"
#include "commands.h"
#include "error.h"
#include "optimize.h"
#include "stats_json.h"
#include "tin_io.h"
#include "validate.h"

namespace tinopt::cli {
namespace {

struct OptimizeArgs {
  std::string input, output, report;
  std::string strategy = "anneal", energy = "c", schedule = "adaptive";
  double gamma = 4, max_dihedral_deg = 120, t0_factor = 0, cooling = 0.9;
  int sweeps_per_level = 0, max_levels = 1000, threads = 2;
  std::size_t swaps = 1000;
  std::uint64_t seed = 1;
  bool general = false, ascii = false, overwrite = false, quiet = false;
};

OptimizeOptions to_options(const OptimizeArgs& a) {
  OptimizeOptions o;
  o.strategy = a.strategy == "anneal"   ? Strategy::Anneal
               : a.strategy == "greedy" ? Strategy::Greedy
               : a.strategy == "none"   ? Strategy::None
                                        : Strategy::Randomize;
  o.energy.kind = a.energy == "c" ? EnergyKind::Cosine : a.energy == "alpha" ? EnergyKind::Angle : EnergyKind::Curvature;
  o.energy.gamma = a.gamma;
  o.rules.max_dihedral = a.max_dihedral_deg * std::numbers::pi / 180;
  o.rules.terrain = !a.general;
  o.seed = a.seed;
  o.schedule = a.schedule == "paper" ? Schedule::Paper : Schedule::Adaptive;
  o.t0_factor = a.t0_factor;
  o.sweeps_per_level = a.sweeps_per_level;
  o.cooling = a.cooling;
  o.max_levels = a.max_levels;
  o.random_swaps = a.swaps;
  o.threads = a.threads;
  return o;
}

void write_report(const OptimizeReport& r, const std::string& path, bool overwrite) {
  AtomicFile file(path, overwrite);
  {
    std::ofstream out(file.temp_path());
    out << to_json(r).dump(2) << "\n";
    if (!out.flush()) throw Error(path + ": cannot write report");
  }
  file.commit();
}

void run_optimize(const OptimizeArgs& a) {
  const OptimizeOptions options = to_options(a);
  tin_format_from_path(a.output);  // a bad extension fails before the work
  check_output_path(a.output, a.overwrite);
  if (!a.report.empty()) check_output_path(a.report, a.overwrite);

  Tin tin = read_tin(a.input);
  if (!a.general) {
    if (make_counter_clockwise(tin) && !a.quiet)
      std::fprintf(stderr, "tinopt: %s is wound clockwise; reversed its triangles to face up\n", a.input.c_str());
    const Validation v = validate(tin, {.terrain = true, .require_single_boundary = false});
    if (!v.ok)
      throw Error(a.input + ": not a valid terrain TIN (" + v.problems.front() +
                  "); use --general for a 3D mesh");
  }
  const bool show = !a.quiet && isatty(STDERR_FILENO);
  LevelFn on_level;
  if (show)
    on_level = [](const LevelLog& l) {
      std::fprintf(stderr, "\rlevel %4d  T %-10.4g swaps %-9zu F %-14.8g", l.level, l.temperature, l.swaps, l.energy);
      std::fflush(stderr);
    };
  const OptimizeReport r = optimize(tin, options, on_level);
  if (show && !r.log.empty()) std::fputc('\n', stderr);

  write_tin(tin, a.output, {.ascii = a.ascii, .overwrite = a.overwrite});
  if (!a.report.empty()) write_report(r, a.report, a.overwrite);
  if (!a.quiet) {
    const double change = r.energy_before != 0 ? 100 * (r.energy_after - r.energy_before) / r.energy_before : 0;
    std::fprintf(stderr, "tinopt: %s, F^%s (gamma %g) %.6g -> %.6g (%+.1f %%), %d levels, %zu swaps in %.2f s",
                 r.strategy.c_str(), r.energy.c_str(), r.gamma, r.energy_before, r.energy_after, change, r.levels,
                 r.swaps, r.seconds);
    if (r.max_levels_hit) std::fprintf(stderr, " (stopped at --max-levels)");
    std::fprintf(stderr, "; wrote %s\n", a.output.c_str());
  }
}

}  // namespace

void add_optimize_command(CLI::App& app) {
  auto a = std::make_shared<OptimizeArgs>();
  CLI::App* cmd = app.add_subcommand("optimize", "Swap edges so the TIN follows the sharp features");
  cmd->add_option("tin", a->input, "Input TIN (.ply, .obj or .off)")->required();
  cmd->add_option("-o,--output", a->output, "Output TIN (.ply, .obj or .off)")->required();
  cmd->add_option("--strategy", a->strategy, "anneal | greedy | none | randomize")
      ->check(CLI::IsMember({"anneal", "greedy", "none", "randomize"}))
      ->capture_default_str();
  cmd->add_option("--energy", a->energy, "c: [l(1-cos a)]^(1/g) | alpha: [l a]^(1/g) | curvature (Dyn et al.)")
      ->check(CLI::IsMember({"c", "alpha", "curvature"}))
      ->capture_default_str();
  cmd->add_option("--gamma", a->gamma, "Bias exponent gamma >= 1")->capture_default_str();
  cmd->add_option("--max-dihedral", a->max_dihedral_deg, "No swap may create a dihedral angle above this (degrees)")
      ->capture_default_str();
  cmd->add_flag("--general", a->general, "A general 3D mesh: no upward-facing rule");
  cmd->add_option("--seed", a->seed, "Random seed (same seed, same output bytes)")->capture_default_str();
  cmd->add_option("--report", a->report, "Write the optimiser's report (JSON)");
  cmd->add_option("--schedule", a->schedule, "Annealing schedule: adaptive | paper")
      ->check(CLI::IsMember({"adaptive", "paper"}))
      ->capture_default_str();
  cmd->add_option("--t0-factor", a->t0_factor,
                  "First temperature scale; paper: T0 = -factor * min dF (default 2), adaptive: a multiple of the "
                  "calibrated T0 (default 1)");
  cmd->add_option("--sweeps-per-level", a->sweeps_per_level,
                  "Visits of every edge per temperature (default: paper 5, adaptive 2)");
  cmd->add_option("--cooling", a->cooling, "T <- cooling * T after each level")->capture_default_str();
  cmd->add_option("--max-levels", a->max_levels, "Safety cap on temperature levels")->capture_default_str();
  cmd->add_option("--threads", a->threads,
                  "Optimise large TINs (>= 50 k edges) in this many parts on as many threads; 1 or 2 "
                  "(the output depends on it, not on the machine)")
      ->check(CLI::Range(1, 2))
      ->capture_default_str();
  cmd->add_option("--swaps", a->swaps, "randomize: number of random allowed swaps")->capture_default_str();
  cmd->add_flag("--ascii", a->ascii, "Write ASCII PLY instead of binary");
  cmd->add_flag("--overwrite", a->overwrite, "Replace existing output files");
  cmd->add_flag("-q,--quiet", a->quiet, "No progress or summary on stderr");
  cmd->callback([a] { run_optimize(*a); });
}

}  // namespace tinopt::cli
