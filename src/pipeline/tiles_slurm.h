// Slurm batch scripts for a tiled job (`tinopt tiles plan`): one array task per tile, then the merge.
//   JOB/slurm/tiles.sbatch  array job, task i runs `tinopt tiles run JOB --tile i`; logs in JOB/slurm/logs/
//   JOB/slurm/merge.sbatch  `tinopt tiles merge JOB -o OUTDIR`
//   JOB/slurm/submit.sh     submits the array, then the merge with --dependency=afterok on it
#pragma once
#include <cstddef>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace tinopt {

struct SlurmOptions {
  std::string tinopt = "tinopt";  // the binary the jobs call: an absolute path, or a name found on PATH
  std::string merge_output;       // OUTDIR of the merge (required)
  bool overwrite = false;         // the merge replaces an existing OUTDIR
  std::string partition;          // empty: the cluster's default partition
  std::string account;            // empty: the user's default account
  std::string time_limit = "02:00:00";  // per tile, and for the merge; Slurm's formats (MM, HH:MM:SS, D-HH, ...)
  // Memory per tile task. 0: the manifest's memory_per_tile_bytes plus 25 %; no --mem line (the cluster's
  // default) when the manifest has no estimate. Always rounded up to MiB.
  std::size_t mem_bytes = 0;
  // Memory of the merge task, which holds one whole TIN of the job. 0: the manifest's memory_merge_bytes plus
  // 25 %; no --mem line when the manifest has no estimate (a job planned by an earlier build). Rounded up to MiB.
  std::size_t merge_mem_bytes = 0;
  int cpus = 2;          // --cpus-per-task, tiles and merge
  int max_parallel = 0;  // at most this many tiles at once (--array=...%N); 0: as many as Slurm schedules
};

struct SlurmScripts {
  std::string array_script, merge_script, submit_script;
};

// The three scripts' text for the job folder `job_dir` (used as given: pass an absolute path) and its
// manifest. Throws Error naming job_dir/manifest.json when the manifest is not a tinopt-tiles manifest with
// at least one tile, and Error for options that cannot be written into a script.
SlurmScripts slurm_scripts(const std::string& job_dir, const nlohmann::json& manifest, const SlurmOptions& o);

// Reads JOB/manifest.json, writes JOB/slurm/tiles.sbatch, merge.sbatch and submit.sh (executable), each
// complete or absent, and creates JOB/slurm/logs/. Relative paths in job_dir, o.tinopt (when it holds a
// '/') and o.merge_output are made absolute first, so the jobs work from any folder. Returns the three
// paths in that order. Throws Error naming the manifest when it is missing or unreadable.
std::vector<std::string> write_slurm_scripts(const std::string& job_dir, const SlurmOptions& o);

// `s` as one bash word: unchanged when it is made of characters bash never interprets, otherwise in single
// quotes (a ' inside becomes '\''). Any byte string, newlines included, survives.
std::string shell_quote(const std::string& s);

// `s` as one argument of an #SBATCH line (sbatch's own parser, not bash's): in double quotes, with " and
// \ escaped by a backslash.
std::string sbatch_quote(const std::string& s);

}  // namespace tinopt
