// tinopt optimize IN_TIN -o OUT_TIN: swap edges so the TIN follows the sharp features.
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "io/output_dir.h"
#include "commands.h"
#include "crs/crs.h"
#include "core/error.h"
#include "crs/frame.h"
#include "optimize/optimize.h"
#include "options.h"
#include "pipeline/stages.h"
#include "report/stats_json.h"
#include "io/tin_io.h"
#include "core/validate.h"

namespace tinopt::cli {
namespace {

struct OptimizeCommandArgs {
  std::string input, output, report, t_srs;
  OptimizeArgs optimize;
  bool ascii = false, overwrite = false, quiet = false;
};

void write_report(const OptimizeReport& r, const std::string& staged, const std::string& path) {
  std::ofstream out(staged);
  out << to_json(r).dump(2) << "\n";
  if (!out.flush()) throw Error(path + ": cannot write report: " + std::strerror(errno));
}

void run_optimize(const OptimizeCommandArgs& a) {
  const OptimizeOptions options = to_optimize_options(a.optimize);
  const std::string target = a.t_srs.empty() ? std::string() : crs_from_user_input(a.t_srs);  // fails early
  tin_format_from_path(a.output);  // a bad extension fails before the work
  // Both outputs are checked (and their folders written to) now, and appear together at the end.
  OutputFiles outputs(a.overwrite);
  const std::string staged_tin = outputs.add(a.output);
  const std::string staged_report = a.report.empty() ? std::string() : outputs.add(a.report);

  Tin tin = read_tin(a.input);
  std::unique_ptr<TerminalProgress> bar;
  const StageHooks hooks = terminal_hooks(a.quiet, bar);
  const std::size_t held =
      tin.vertices.capacity() * sizeof(Vec3) + (tin.triangles.capacity() + tin.neighbours.capacity()) * sizeof(Triangle);
  warn_if_memory_short(hooks, a.input, tin.vertices.size(), held, kOptimizeMemory);
  if (!target.empty() && tin.crs.empty()) throw Error(a.input + ": --t_srs needs the TIN's CRS, and it has none");
  if (!a.optimize.general) {
    if (make_counter_clockwise(tin) && !a.quiet)
      std::fprintf(stderr, "tinopt: %s is wound clockwise; reversed its triangles to face up\n", a.input.c_str());
    const Validation v = validate(tin, {.terrain = true, .require_single_boundary = false});
    if (!v.ok)
      throw Error(a.input + ": not a valid terrain TIN (" + v.problems.front() +
                  "); use --general for a 3D mesh");
  }
  // Lon/lat or feet over metres: optimise in the metric frame, then give back the vertices as read.
  FramedTin framed = tin_into_frame(std::move(tin), {.verb = "optimised"}, hooks);
  const LevelFn on_level = level_display(a.quiet);
  const OptimizeReport r = optimize(framed.tin, options, on_level);
  if (on_level && !r.log.empty()) std::fputc('\n', stderr);
  tin = tin_for_output(framed, std::move(framed.tin), target);
  write_tin(tin, staged_tin, {.ascii = a.ascii, .overwrite = true});
  if (!a.report.empty()) write_report(r, staged_report, a.report);
  outputs.commit();
  if (!a.quiet) {
    const double change = r.energy_before != 0 ? 100 * (r.energy_after - r.energy_before) / r.energy_before : 0;
    std::fprintf(stderr, "tinopt: %s, F^%s (gamma %g) %.6g -> %.6g (%+.1f %%), %d levels, %zu swaps in %.2f s",
                 r.strategy.c_str(), r.energy.c_str(), r.gamma, r.energy_before, r.energy_after, change, r.levels,
                 r.swaps, r.seconds);
    if (r.greedy_kept) std::fprintf(stderr, " (greedy descent: lower F than the %d chains)", r.chains);
    else if (r.chains > 1) std::fprintf(stderr, " (best of %d chains: #%d)", r.chains, r.chain + 1);
    if (r.pilot.start == PilotStart::Greedy) std::fprintf(stderr, " (greedy descent instead, chosen by a pilot)");
    else if (r.pilot.windows > 0) std::fprintf(stderr, " (%s start, chosen by a pilot)", to_string(r.pilot.start));
    if (r.max_levels_hit) std::fprintf(stderr, " (stopped at --max-levels)");
    std::fprintf(stderr, "; wrote %s\n", a.output.c_str());
  }
}

}  // namespace

void add_optimize_command(CLI::App& app) {
  auto a = std::make_shared<OptimizeCommandArgs>();
  CLI::App* cmd = app.add_subcommand("optimize", "Swap edges so the TIN follows the sharp features");
  cmd->add_option("tin", a->input, "Input TIN (" + tin_extensions(true) + " LandXML)")->required();
  cmd->add_option("-o,--output", a->output, tin_output_help())->required();
  add_optimize_options(cmd, a->optimize);
  cmd->add_option("--report", a->report, "Write the optimiser's report (JSON)");
  cmd->add_option("--t_srs", a->t_srs, "Write the TIN in this CRS (the input's by default)");
  cmd->add_flag("--ascii", a->ascii, "Write ASCII PLY instead of binary");
  cmd->add_flag("--overwrite", a->overwrite, "Replace existing output files");
  cmd->add_flag("-q,--quiet", a->quiet, "No progress or summary on stderr");
  cmd->callback([a] { run_optimize(*a); });
}

}  // namespace tinopt::cli
