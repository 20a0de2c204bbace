// tinopt run INPUT... -o OUTDIR: points -> Delaunay and optimised TINs, their height curves, a report.
#include <cstdio>
#include <memory>

#include "commands.h"
#include "options.h"
#include "pipeline/run_pipeline.h"

namespace tinopt::cli {
namespace {

void run_run(const RunArgs& a) {
  const RunOptions o = to_run_options(a);

  std::unique_ptr<TerminalProgress> bar;
  RunHooks hooks;
  static_cast<StageHooks&>(hooks) = terminal_hooks(a.quiet, bar);
  hooks.on_level = level_display(a.quiet);
  const RunResult r = run_pipeline(o, hooks);
  if (a.quiet) return;
  print_run_summary(r, a.run.outdir, hooks.on_level != nullptr);
}

}  // namespace

void add_run_command(CLI::App& app, int argc, char** argv) {
  auto a = std::make_shared<RunArgs>();
  for (int i = 0; i < argc; ++i) a->run.command_line += (i ? " " : "") + std::string(argv[i]);
  CLI::App* cmd = app.add_subcommand(
      "run", "Points -> Delaunay and optimised TINs, their height curves and a report (report.json, report.html)");
  cmd->add_option("inputs", a->run.inputs, "Point files (text, LAS, rasters, point layers)")->required();
  cmd->add_option("-o,--output", a->run.outdir, "Output folder")->required();
  add_run_options(cmd, *a);
  cmd->add_flag("--overwrite", a->run.overwrite, "Write into an output folder that is not empty");
  cmd->add_flag("-q,--quiet", a->quiet, "No progress or summary on stderr");
  cmd->callback([a] { run_run(*a); });
}

}  // namespace tinopt::cli
