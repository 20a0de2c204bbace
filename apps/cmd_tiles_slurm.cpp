// tinopt tiles slurm JOB -o OUTDIR [--partition P] [--time T] [--mem MiB] [--merge-mem MiB] [--cpus N]
//   [--max-parallel N] [--account A] [--tinopt PATH] [--overwrite] [--submit]
// Writes the Slurm scripts of a planned tiled job (pipeline/tiles_slurm.h); --submit runs JOB/slurm/submit.sh.
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>

#include "commands.h"
#include "core/error.h"
#include "pipeline/tiles_slurm.h"

namespace tinopt::cli {
namespace {

struct TilesSlurmArgs {
  std::string job;
  SlurmOptions slurm;
  std::size_t mem_mib = slurm.mem_bytes / (1024 * 1024);
  std::size_t merge_mem_mib = slurm.merge_mem_bytes / (1024 * 1024);
  bool submit = false;
};

// The binary running now, so the jobs call the same tinopt; "tinopt" (found on PATH) if unknown.
std::string running_binary() {
  std::error_code ec;
  const std::filesystem::path p = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec || p.empty() ? std::string("tinopt") : p.string();
}

bool on_path(const std::string& name) {
  const char* path = std::getenv("PATH");
  std::string dirs = path ? path : "";
  std::size_t start = 0;
  while (start <= dirs.size()) {
    const std::size_t end = std::min(dirs.find(':', start), dirs.size());
    const std::string dir = end > start ? dirs.substr(start, end - start) : ".";
    if (::access((dir + "/" + name).c_str(), X_OK) == 0) return true;
    start = end + 1;
  }
  return false;
}

void run_tiles_slurm(TilesSlurmArgs a) {
  if (a.submit && !on_path("sbatch"))
    throw Error("--submit: sbatch is not on PATH; run on a machine with Slurm's commands, or leave out --submit "
                "to write the scripts only");
  a.slurm.mem_bytes = a.mem_mib * 1024 * 1024;
  a.slurm.merge_mem_bytes = a.merge_mem_mib * 1024 * 1024;
  const std::vector<std::string> paths = write_slurm_scripts(a.job, a.slurm);
  for (const std::string& p : paths) std::printf("%s\n", p.c_str());
  if (!a.submit) {
    std::printf("submit with: bash %s\n", shell_quote(paths.back()).c_str());
    return;
  }
  std::fflush(stdout);
  const int rc = std::system(("bash " + shell_quote(paths.back())).c_str());
  if (rc != 0) {
    const int code = WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
    throw Error(paths.back() + ": submitting failed (exit " + std::to_string(code) + ")");
  }
}

}  // namespace

void add_tiles_slurm_command(CLI::App* tiles) {
  auto a = std::make_shared<TilesSlurmArgs>();
  a->slurm.tinopt = running_binary();
  CLI::App* cmd = tiles->add_subcommand(
      "slurm", "Write Slurm scripts for a planned job: an array job of its tiles, then the merge");
  cmd->add_option("job", a->job, "Job folder written by tinopt tiles plan")->required();
  cmd->add_option("-o,--output", a->slurm.merge_output, "Output folder of the merge (as tinopt run -o)")->required();
  cmd->add_flag("--overwrite", a->slurm.overwrite, "The merge replaces an existing output folder");
  cmd->add_option("--partition", a->slurm.partition, "Slurm partition (default: the cluster's)");
  cmd->add_option("--account", a->slurm.account, "Slurm account (default: yours)");
  cmd->add_option("--time", a->slurm.time_limit, "Time limit of each tile and of the merge")->capture_default_str();
  cmd->add_option("--mem", a->mem_mib, "MiB per tile task (default: the manifest's estimate per tile + 25 %)");
  cmd->add_option("--merge-mem", a->merge_mem_mib,
                  "MiB for the merge task, which holds the whole TIN (default: the manifest's estimate + 25 %)");
  cmd->add_option("--cpus", a->slurm.cpus, "CPUs per task")->capture_default_str()->check(CLI::PositiveNumber);
  cmd->add_option("--max-parallel", a->slurm.max_parallel, "At most this many tiles at once (0: no limit)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--tinopt", a->slurm.tinopt, "The tinopt binary the jobs run (default: this one)");
  cmd->add_flag("--submit", a->submit, "Submit the scripts now (runs JOB/slurm/submit.sh)");
  cmd->callback([a] { run_tiles_slurm(*a); });
}

}  // namespace tinopt::cli
