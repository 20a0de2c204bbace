#include "pipeline/tiles_slurm.h"

#include <sys/stat.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/error.h"
#include "io/atomic_file.h"

namespace fs = std::filesystem;

namespace tinopt {
namespace {

constexpr std::uint64_t kMiB = 1024 * 1024;

// Characters that mean nothing to bash (nor to sbatch's #SBATCH parser) anywhere in a word.
bool plain_word(const std::string& s) {
  if (s.empty()) return false;
  for (const unsigned char c : s) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    std::string_view("_./:=@%+,-").find(static_cast<char>(c)) != std::string_view::npos;
    if (!ok) return false;
  }
  return true;
}

std::string manifest_path(const std::string& job_dir) { return (fs::path(job_dir) / "manifest.json").string(); }

// The number of tiles, after checking what the scripts rely on.
std::size_t check_manifest(const std::string& path, const nlohmann::json& m) {
  const auto fail = [&](const std::string& why) { return Error(path + ": " + why); };
  if (!m.is_object() || !m.contains("format") || m["format"] != "tinopt-tiles")
    throw fail("not a tinopt-tiles manifest (\"format\" is not \"tinopt-tiles\")");
  if (!m.contains("version") || !m["version"].is_number_integer())
    throw fail("tiles manifest without an integer \"version\"");
  if (m["version"] != 1)
    throw fail("tiles manifest version " + m["version"].dump() + " is not supported (this tinopt reads version 1)");
  if (!m.contains("tiles") || !m["tiles"].is_array()) throw fail("tiles manifest without a \"tiles\" array");
  const nlohmann::json& tiles = m["tiles"];
  if (tiles.empty()) throw fail("the tiles manifest has no tiles: nothing to run");
  for (std::size_t i = 0; i < tiles.size(); ++i) {
    const nlohmann::json& t = tiles[i];
    if (!t.is_object() || !t.contains("id") || !t["id"].is_number_integer() || t["id"].get<std::int64_t>() < 0 ||
        t["id"].get<std::uint64_t>() != i)
      throw fail("tiles[" + std::to_string(i) + "] has no \"id\": " + std::to_string(i) +
                 " (the ids must be 0..N-1 in order, the Slurm array indices)");
  }
  for (const char* key : {"memory_per_tile_bytes", "memory_merge_bytes"})
    if (m.contains(key) && (!m[key].is_number_integer() || m[key].get<std::int64_t>() < 0))
      throw fail("\"" + std::string(key) + "\" is not a non-negative integer");
  return tiles.size();
}

// MiB for a task: `given`, else the manifest's estimate `key` plus 25 %; 0 when neither says.
std::uint64_t mem_mib(const nlohmann::json& m, std::uint64_t given, const char* key, const std::string& path) {
  std::uint64_t bytes = given;
  if (bytes == 0 && m.contains(key)) {
    const std::uint64_t est = m[key].get<std::uint64_t>();
    if (est > UINT64_MAX / 2) throw Error(path + ": \"" + key + "\" " + std::to_string(est) + " is too large");
    bytes = est + (est + 3) / 4;  // +25 %, rounded up
  }
  return bytes / kMiB + (bytes % kMiB != 0);
}

void check_option(const std::string& what, const std::string& value) {
  if (value.find_first_of("\n\r") != std::string::npos)
    throw Error("tinopt tiles slurm: the " + what + " holds a line break, which no #SBATCH line can hold");
}

void check_options(const std::string& job_dir, const SlurmOptions& o) {
  check_option("job folder", job_dir);
  check_option("tinopt path", o.tinopt);
  check_option("merge output folder", o.merge_output);
  check_option("partition", o.partition);
  check_option("account", o.account);
  // Slurm's log file names treat a backslash as "no % patterns": the per-tile logs would collide.
  if (job_dir.find('\\') != std::string::npos)
    throw Error(job_dir + ": a job folder with a backslash in its path cannot hold Slurm's log file names");
  if (o.tinopt.empty()) throw Error("tinopt tiles slurm: no tinopt binary for the jobs to call");
  if (o.merge_output.empty()) throw Error("tinopt tiles slurm: no output folder for the merge (-o)");
  if (o.cpus < 1) throw Error("tinopt tiles slurm: --cpus must be at least 1, got " + std::to_string(o.cpus));
  if (o.max_parallel < 0)
    throw Error("tinopt tiles slurm: --max-parallel must be 0 (no limit) or more, got " + std::to_string(o.max_parallel));
  const bool time_ok = o.time_limit == "UNLIMITED" || o.time_limit == "INFINITE" ||
                       (!o.time_limit.empty() && o.time_limit.find_first_not_of("0123456789:-") == std::string::npos);
  if (!time_ok)
    throw Error("tinopt tiles slurm: --time '" + o.time_limit + "' is not a Slurm time (HH:MM:SS, MM, D-HH:MM, ...)");
}

// The #SBATCH lines both scripts share.
std::string resource_lines(const SlurmOptions& o, std::uint64_t mib) {
  std::ostringstream s;
  s << "#SBATCH --cpus-per-task=" << o.cpus << "\n";
  if (mib > 0) s << "#SBATCH --mem=" << mib << "M\n";
  s << "#SBATCH --time=" << o.time_limit << "\n";
  if (!o.partition.empty()) s << "#SBATCH --partition=" << sbatch_quote(o.partition) << "\n";
  if (!o.account.empty()) s << "#SBATCH --account=" << sbatch_quote(o.account) << "\n";
  return s.str();
}

// A log file name for --output: a literal % is %% there.
std::string log_pattern(const std::string& dir, const std::string& name) {
  std::string p;
  for (const char c : dir) {
    if (c == '%') p += '%';
    p += c;
  }
  return sbatch_quote(p + "/" + name);
}

void write_script(const std::string& path, const std::string& text, bool executable) {
  AtomicFile file(path, true);
  {
    std::ofstream out(file.temp_path(), std::ios::binary);
    out << text;
    out.close();
    if (!out) throw Error(path + ": cannot write the script");
  }
  if (executable) {  // x wherever r is: the umask stays in charge
    struct stat st {};
    if (::stat(file.temp_path().c_str(), &st) != 0 ||
        ::chmod(file.temp_path().c_str(), st.st_mode | ((st.st_mode & 0444) >> 2)) != 0)
      throw Error(path + ": cannot make the script executable");
  }
  file.commit();
}

// `p` absolute, without a trailing '/'.
std::string absolute_path(const std::string& p) {
  fs::path a = fs::absolute(p).lexically_normal();
  if (a.filename().empty() && a.has_parent_path() && a != a.root_path()) a = a.parent_path();
  return a.string();
}

}  // namespace

std::string shell_quote(const std::string& s) {
  if (plain_word(s)) return s;
  std::string q = "'";
  for (const char c : s) {
    if (c == '\'')
      q += "'\\''";
    else
      q += c;
  }
  return q + "'";
}

std::string sbatch_quote(const std::string& s) {
  if (plain_word(s)) return s;
  std::string q = "\"";
  for (const char c : s) {
    if (c == '"' || c == '\\') q += '\\';
    q += c;
  }
  return q + "\"";
}

SlurmScripts slurm_scripts(const std::string& job_dir, const nlohmann::json& manifest, const SlurmOptions& o) {
  const std::string mpath = manifest_path(job_dir);
  const std::size_t n = check_manifest(mpath, manifest);
  check_options(job_dir, o);
  // A tile holds its tile and halo, the merge a whole TIN of the job: each asks for its own estimate.
  const std::uint64_t mib = mem_mib(manifest, o.mem_bytes, "memory_per_tile_bytes", mpath);
  const std::uint64_t merge_mib = mem_mib(manifest, o.merge_mem_bytes, "memory_merge_bytes", mpath);
  const std::string slurm_dir = (fs::path(job_dir) / "slurm").string(), logs = slurm_dir + "/logs";
  const std::string array_path = slurm_dir + "/tiles.sbatch", merge_path = slurm_dir + "/merge.sbatch";
  const std::string tinopt = shell_quote(o.tinopt), job = shell_quote(job_dir);

  SlurmScripts s;
  std::ostringstream a;
  a << "#!/bin/bash\n"
    << "#SBATCH --job-name=tinopt-tiles\n"
    << "#SBATCH --array=0-" << n - 1;
  if (o.max_parallel > 0) a << "%" << o.max_parallel;
  a << "\n" << resource_lines(o, mib) << "#SBATCH --output=" << log_pattern(logs, "tile-%a.out") << "\n"
    << "# Written by tinopt tiles slurm: array task i runs tile i of the " << n << " tile(s) of\n"
    << "# " << shell_quote(mpath) << ". Re-run some tiles (the ids are the array indices):\n"
    << "#   sbatch --array=3,7 " << shell_quote(array_path) << "\n"
    << "set -euo pipefail\n"
    << "exec " << tinopt << " tiles run " << job << " --tile \"$SLURM_ARRAY_TASK_ID\"\n";
  s.array_script = a.str();

  std::ostringstream m;
  m << "#!/bin/bash\n"
    << "#SBATCH --job-name=tinopt-merge\n"
    << resource_lines(o, merge_mib) << "#SBATCH --output=" << log_pattern(logs, "merge.out") << "\n"
    << "#SBATCH --kill-on-invalid-dep=yes\n"
    << "# Written by tinopt tiles slurm: merges the tiles of " << job << " into " << shell_quote(o.merge_output) << ".\n"
    << "# submit.sh submits it to start once every tile succeeded (--dependency=afterok); when a tile\n"
    << "# fails, Slurm cancels it (--kill-on-invalid-dep).\n"
    << "set -euo pipefail\n"
    << "exec " << tinopt << " tiles merge " << job << " -o " << shell_quote(o.merge_output)
    << (o.overwrite ? " --overwrite" : "") << "\n";
  s.merge_script = m.str();

  std::string throttle;  // built by appends: GCC 12 warns falsely on "%" + string
  if (o.max_parallel > 0) throttle.append("%").append(std::to_string(o.max_parallel));
  std::ostringstream u;
  u << "#!/bin/bash\n"
    << "# Written by tinopt tiles slurm: submits the " << n << " tile(s) of " << job << " as one array job,\n"
    << "# then the merge, which starts when every tile succeeded. Logs: " << shell_quote(logs) << "/.\n"
    << "#   submit.sh        every tile, then the merge\n"
    << "#   submit.sh 3,7    only tiles 3 and 7 (after they failed), then the merge\n"
    << "set -euo pipefail\n"
    << "command -v sbatch >/dev/null || { echo \"submit.sh: sbatch not found: run this where Slurm is installed\" >&2; exit 1; }\n"
    << "jid=$(sbatch --parsable ${1:+--array=\"$1" << throttle << "\"} " << shell_quote(array_path) << ")\n"
    << "mid=$(sbatch --parsable --dependency=afterok:${jid%%;*} " << shell_quote(merge_path) << ")\n"
    << "echo \"tiles: job ${jid%%;*} (array ${1:-0-" << n - 1 << "}" << throttle << ")\"\n"
    << "echo \"merge: job ${mid%%;*}, after every tile succeeded\"\n"
    << "printf 'logs:  %s\\n' " << shell_quote(logs + "/") << "\n";
  s.submit_script = u.str();
  return s;
}

std::vector<std::string> write_slurm_scripts(const std::string& job_dir, const SlurmOptions& o) {
  const std::string job = absolute_path(job_dir), mpath = manifest_path(job);
  std::error_code ec;
  if (!fs::is_regular_file(mpath, ec)) throw Error(mpath + ": no tiles manifest (write one with tinopt tiles plan)");
  nlohmann::json manifest;
  {
    std::ifstream in(mpath, std::ios::binary);
    if (!in) throw Error(mpath + ": cannot read the tiles manifest");
    try {
      manifest = nlohmann::json::parse(in);
    } catch (const nlohmann::json::parse_error& e) {
      throw Error(mpath + ": not valid JSON (byte " + std::to_string(e.byte) + ")");
    } catch (const nlohmann::json::exception&) {
      throw Error(mpath + ": cannot read the tiles manifest");
    }
  }
  SlurmOptions abs = o;
  if (abs.tinopt.find('/') != std::string::npos) abs.tinopt = absolute_path(abs.tinopt);
  if (!abs.merge_output.empty()) abs.merge_output = absolute_path(abs.merge_output);
  const SlurmScripts s = slurm_scripts(job, manifest, abs);

  const fs::path dir = fs::path(job) / "slurm";
  fs::create_directories(dir / "logs", ec);
  if (ec) throw Error((dir / "logs").string() + ": cannot create the folder: " + ec.message());
  const std::vector<std::string> paths = {(dir / "tiles.sbatch").string(), (dir / "merge.sbatch").string(),
                                          (dir / "submit.sh").string()};
  write_script(paths[0], s.array_script, false);
  write_script(paths[1], s.merge_script, false);
  write_script(paths[2], s.submit_script, true);
  return paths;
}

}  // namespace tinopt
