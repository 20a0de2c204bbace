// tinopt tiles plan | run | merge | list | slurm: the same job as `run`, cut into tiles that run as independent
// jobs (docs/scale.md). plan records the run options it was given; run and merge parse them again with the
// same option groups, so a tile honours exactly what `run` would.
#include <algorithm>
#include <cstdio>
#include <memory>

#include "commands.h"
#include "core/error.h"
#include "options.h"
#include "pipeline/tiles.h"

namespace tinopt::cli {
namespace {

// The words that give `o` its value again ("--seed 7", "--keep-noise"), for the options the user set.
std::vector<std::string> given_words(const CLI::App* cmd, const std::vector<std::string>& skip) {
  std::vector<std::string> words;
  for (const CLI::Option* o : cmd->get_options()) {
    if (o->count() == 0 || o->get_positional()) continue;
    const std::string name = o->get_lnames().empty() ? "-" + o->get_snames().front() : "--" + o->get_lnames().front();
    if (std::find(skip.begin(), skip.end(), name) != skip.end()) continue;
    if (o->get_expected_max() == 0) {
      // A flag: its recorded results say whether it was given in its negated form (--raster-hull{false}).
      for (const std::string& r : o->results()) words.push_back(name + "=" + r);
      continue;
    }
    for (const std::string& r : o->results()) {
      words.push_back(name);
      words.push_back(r);
    }
  }
  return words;
}

// The run options a plan recorded.
RunOptions recorded_run_options(const TileJob& job) {
  RunArgs a;
  CLI::App parser{"tiles options"};
  parser.allow_extras(false);
  add_run_options(&parser, a);
  std::vector<std::string> args = job.option_args;
  std::reverse(args.begin(), args.end());  // CLI11 takes a vector last word first
  try {
    parser.parse(args);
  } catch (const CLI::ParseError& e) {
    throw Error(job.dir + "/manifest.json: its options do not parse: " + e.what());
  }
  return to_run_options(a);
}

struct PlanArgs {
  RunArgs run;
  TilePlanOptions plan;
  double budget_gib = static_cast<double>(kTileBudgetBytes) / (1 << 30);
};

void run_plan(const PlanArgs& a, const CLI::App* cmd) {
  TilePlanOptions o = a.plan;
  o.run = to_run_options(a.run);
  o.run.inputs = a.run.run.inputs;
  o.memory_budget = static_cast<std::size_t>(a.budget_gib * (1 << 30));
  o.option_args = given_words(cmd, {"--output", "--tile-size", "--halo", "--memory-budget", "--overwrite", "--quiet", "--help"});
  std::unique_ptr<TerminalProgress> bar;
  const StageHooks hooks = terminal_hooks(a.run.quiet, bar);
  const TileJob job = plan_tiles(o, hooks);
  if (a.run.quiet) return;
  std::fprintf(stderr, "tinopt: %zu points in %zu %s of %g x %g (halo %g); about %.2f GiB per tile run, %.2f GiB for the merge\n",
               job.points, job.tiles.size(), job.tiles.size() == 1 ? "tile" : "tiles", job.tile_size, job.tile_size,
               job.halo, job.manifest["memory_per_tile_bytes"].get<double>() / (1 << 30),
               job.manifest["memory_merge_bytes"].get<double>() / (1 << 30));
  std::fprintf(stderr, "tinopt: next: scripts/tiles-parallel.sh %s OUTDIR, or tinopt tiles slurm %s -o OUTDIR\n",
               job.dir.c_str(), job.dir.c_str());
}

}  // namespace

void add_tiles_command(CLI::App& app, int argc, char** argv) {
  CLI::App* tiles = app.add_subcommand("tiles", "Tiled runs: plan, run one tile, merge; scheduled by GNU parallel or Slurm");
  tiles->require_subcommand(1);

  auto p = std::make_shared<PlanArgs>();
  for (int i = 0; i < argc; ++i) p->run.run.command_line += (i ? " " : "") + std::string(argv[i]);
  CLI::App* plan = tiles->add_subcommand("plan", "Cut the points into tiles with halos: JOB/manifest.json and JOB/tiles/");
  plan->add_option("inputs", p->run.run.inputs, "Point files (text, LAS, rasters, point layers)")->required();
  plan->add_option("-o,--output", p->plan.job_dir, "Job folder")->required();
  plan->add_option("--tile-size", p->plan.tile_size, "Tile side in CRS units, metres for lon/lat (default: from the density and --memory-budget)");
  plan->add_option("--halo", p->plan.halo, "First halo around each tile (default: 8 mean point spacings; grown where needed)");
  plan->add_option("--memory-budget", p->budget_gib, "Peak memory of one tile run the default tile size aims at (GiB)")
      ->capture_default_str();
  add_run_options(plan, p->run);
  plan->add_flag("--overwrite", p->plan.overwrite, "Replace the job in a folder that holds one");
  plan->add_flag("-q,--quiet", p->run.quiet, "No progress or summary on stderr");
  plan->callback([p, plan] { run_plan(*p, plan); });

  struct One {
    std::string job;
    int tile = -1;
    bool quiet = false;
  };
  auto r = std::make_shared<One>();
  CLI::App* run = tiles->add_subcommand("run", "Build one tile's share of the TIN and its contour pieces (one job)");
  run->add_option("job", r->job, "Job folder")->required();
  run->add_option("--tile", r->tile, "Tile id (0 .. tiles - 1; SLURM_ARRAY_TASK_ID)")->required();
  run->add_flag("-q,--quiet", r->quiet, "No progress on stderr");
  run->callback([r] {
    const TileJob job = read_tile_job(r->job);
    std::unique_ptr<TerminalProgress> bar;
    RunHooks hooks;
    static_cast<StageHooks&>(hooks) = terminal_hooks(r->quiet, bar);
    const auto status = run_tile(job, r->tile, recorded_run_options(job), hooks);
    if (r->quiet) return;
    // The job's progress, whichever engine runs the tiles: the results folder is shared.
    std::size_t done = 0;
    for (const std::string& s : tile_states(job)) done += s == "done";
    std::fprintf(stderr, "tinopt: tile %d: %zu points with its halo, %zu triangles kept; %zu of %zu tiles done\n", r->tile,
                 status["points_loaded"].get<std::size_t>(), status["owned_triangles"]["optimized"].get<std::size_t>(),
                 done, job.tiles.size());
  });

  struct Merge {
    std::string job, outdir;
    bool overwrite = false, quiet = false;
  };
  auto m = std::make_shared<Merge>();
  CLI::App* merge = tiles->add_subcommand("merge", "Join the tiles into the outputs of `tinopt run`");
  merge->add_option("job", m->job, "Job folder")->required();
  merge->add_option("-o,--output", m->outdir, "Output folder")->required();
  merge->add_flag("--overwrite", m->overwrite, "Write into an output folder that is not empty");
  merge->add_flag("-q,--quiet", m->quiet, "No progress or summary on stderr");
  merge->callback([m, argc, argv] {
    const TileJob job = read_tile_job(m->job);
    RunOptions o = recorded_run_options(job);
    o.outdir = m->outdir;
    o.overwrite = m->overwrite;
    for (int i = 0; i < argc; ++i) o.command_line += (i ? " " : "") + std::string(argv[i]);
    std::unique_ptr<TerminalProgress> bar;
    RunHooks hooks;
    static_cast<StageHooks&>(hooks) = terminal_hooks(m->quiet, bar);
    const RunResult result = merge_tiles(job, o, hooks);
    if (!m->quiet) print_run_summary(result, m->outdir, false);
  });

  struct List {
    std::string job;
    bool states = false;
  };
  auto l = std::make_shared<List>();
  CLI::App* list = tiles->add_subcommand("list", "Print the tile ids, one per line (for GNU parallel)");
  list->add_option("job", l->job, "Job folder")->required();
  list->add_flag("--state", l->states, "Also print each tile's state: done, failed: why, missing");
  list->callback([l] {
    const TileJob job = read_tile_job(l->job);
    const std::vector<std::string> s = l->states ? tile_states(job) : std::vector<std::string>{};
    for (const TileInfo& t : job.tiles)
      if (l->states)
        std::printf("%d\t%s\n", t.id, s[static_cast<std::size_t>(t.id)].c_str());
      else
        std::printf("%d\n", t.id);
  });

  add_tiles_slurm_command(tiles);
}

}  // namespace tinopt::cli
