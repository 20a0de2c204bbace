// Slurm scripts of a tiled job (pipeline/tiles_slurm.h): their text, their quoting as bash runs it, the
// errors for bad manifests, and, where a Slurm controller answers, a real array job and its merge.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <thread>

#include "core/error.h"
#include "pipeline/tiles_slurm.h"
#include "test_util.h"

namespace tinopt {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::Not;

nlohmann::json manifest(int tiles, std::int64_t memory = -1, std::int64_t merge_memory = -1) {
  nlohmann::json m = {{"format", "tinopt-tiles"}, {"version", 1}, {"points", 1000 * tiles}};
  m["tiles"] = nlohmann::json::array();
  for (int i = 0; i < tiles; ++i) m["tiles"].push_back({{"id", i}});
  if (memory >= 0) m["memory_per_tile_bytes"] = memory;
  if (merge_memory >= 0) m["memory_merge_bytes"] = merge_memory;
  return m;
}

SlurmOptions options(const std::string& out = "/data/out") {
  SlurmOptions o;
  o.tinopt = "/opt/tinopt/bin/tinopt";
  o.merge_output = out;
  return o;
}

// Runs `script` with bash, its stdout and stderr in the result.
test::RunResult run_bash(const std::string& script, const test::TempDir& tmp, const std::string& args = "",
                         const std::string& env = "") {
  return test::run_command(env + " /bin/bash " + shell_quote(script) + " " + args, tmp);
}

// A job folder holding `m` as its manifest.
std::string job_with(const test::TempDir& tmp, const std::string& name, const nlohmann::json& m) {
  const std::string job = tmp / name;
  fs::create_directories(job);
  test::write_file(job + "/manifest.json", m.dump(1));
  return job;
}

// A stand-in for a program: writes its arguments, one per line, to `log` (appending), then runs `extra`.
void write_stub(const std::string& path, const std::string& log, const std::string& extra = "") {
  test::write_file(path, "#!/bin/bash\nprintf '%s\\n' \"$@\" >>" + shell_quote(log) + "\necho -- >>" +
                             shell_quote(log) + "\n" + extra);
  fs::permissions(path, fs::perms::owner_all | fs::perms::group_read | fs::perms::group_exec);
}

TEST(TilesSlurm, ShellQuoteKeepsEveryStringOneWordThroughBash) {
  test::TempDir tmp;
  const std::vector<std::string> words = {"plain",  "/a/b-c_d.e:f=g@h%i+j,k", "", "two words", "it's", "''",
                                          "a'b'c", "$HOME", "`id`", "$(id)", "*?[a]", "~root", "\"dq\"",
                                          "back\\slash", "new\nline", "tab\tx", "!x", "a;b&c|d<e>f", "#c"};
  for (const std::string& w : words) {
    test::write_file(tmp / "q.sh", "printf %s " + shell_quote(w) + "\n");
    const test::RunResult r = run_bash(tmp / "q.sh", tmp);
    EXPECT_EQ(r.status, 0) << w << ": " << r.err;
    EXPECT_EQ(r.out, w) << "quoted as " << shell_quote(w);
  }
  EXPECT_EQ(shell_quote("/data/job-1"), "/data/job-1");  // readable where nothing needs quoting
  EXPECT_EQ(shell_quote("it's"), "'it'\\''s'");
  EXPECT_EQ(shell_quote(""), "''");
}

TEST(TilesSlurm, SbatchQuoteUsesDoubleQuotesWithBackslashes) {
  EXPECT_EQ(sbatch_quote("gpu-a100"), "gpu-a100");
  EXPECT_EQ(sbatch_quote("a b"), "\"a b\"");
  EXPECT_EQ(sbatch_quote("it's \"x\" #1"), "\"it's \\\"x\\\" #1\"");  // # would start a comment unquoted
  EXPECT_EQ(sbatch_quote("a\\b"), "\"a\\\\b\"");
}

TEST(TilesSlurm, ArrayScriptHasOneTaskPerTileAndTheManifestsMemory) {
  const SlurmScripts s = slurm_scripts("/data/job", manifest(3, 100 << 20, 400 << 20), options());
  EXPECT_THAT(s.array_script, ::testing::StartsWith("#!/bin/bash\n#SBATCH --job-name=tinopt-tiles\n"));
  EXPECT_THAT(s.array_script, HasSubstr("\n#SBATCH --array=0-2\n"));
  EXPECT_THAT(s.array_script, HasSubstr("\n#SBATCH --cpus-per-task=2\n"));
  EXPECT_THAT(s.array_script, HasSubstr("\n#SBATCH --mem=125M\n"));  // 100 MiB + 25 %
  EXPECT_THAT(s.array_script, HasSubstr("\n#SBATCH --time=02:00:00\n"));
  EXPECT_THAT(s.array_script, HasSubstr("\n#SBATCH --output=/data/job/slurm/logs/tile-%a.out\n"));
  EXPECT_THAT(s.array_script, Not(HasSubstr("--partition")));
  EXPECT_THAT(s.array_script, Not(HasSubstr("--account")));
  EXPECT_THAT(s.array_script, HasSubstr("\nset -euo pipefail\n"));
  EXPECT_THAT(s.array_script,
              ::testing::EndsWith("\nexec /opt/tinopt/bin/tinopt tiles run /data/job --tile \"$SLURM_ARRAY_TASK_ID\"\n"));
  // Every #SBATCH line comes before the first command: sbatch stops reading them there.
  EXPECT_LT(s.array_script.rfind("#SBATCH"), s.array_script.find("set -euo"));

  EXPECT_THAT(s.merge_script, HasSubstr("\n#SBATCH --job-name=tinopt-merge\n"));
  EXPECT_THAT(s.merge_script, HasSubstr("\n#SBATCH --mem=500M\n"));  // its own estimate: a whole TIN of the job
  EXPECT_THAT(s.merge_script, HasSubstr("\n#SBATCH --output=/data/job/slurm/logs/merge.out\n"));
  EXPECT_THAT(s.merge_script, HasSubstr("\n#SBATCH --kill-on-invalid-dep=yes\n"));
  EXPECT_THAT(s.merge_script, Not(HasSubstr("--array")));
  EXPECT_THAT(s.merge_script, ::testing::EndsWith("\nexec /opt/tinopt/bin/tinopt tiles merge /data/job -o /data/out\n"));

  EXPECT_THAT(s.submit_script, HasSubstr("\njid=$(sbatch --parsable ${1:+--array=\"$1\"} /data/job/slurm/tiles.sbatch)\n"));
  EXPECT_THAT(s.submit_script,
              HasSubstr("\nmid=$(sbatch --parsable --dependency=afterok:${jid%%;*} /data/job/slurm/merge.sbatch)\n"));
}

TEST(TilesSlurm, OptionsReachTheDirectives) {
  SlurmOptions o = options();
  o.max_parallel = 4;
  o.partition = "big mem";
  o.account = "geo";
  o.time_limit = "1-00:00:00";
  o.cpus = 8;
  o.mem_bytes = 3 * 1024 * 1024 + 1;  // the options win over the manifest, rounded up to MiB
  o.merge_mem_bytes = 7 * 1024 * 1024;
  o.overwrite = true;
  const SlurmScripts s = slurm_scripts("/data/job", manifest(1, 100 << 20, 400 << 20), o);
  EXPECT_THAT(s.array_script, HasSubstr("\n#SBATCH --array=0-0%4\n"));
  EXPECT_THAT(s.array_script, HasSubstr("\n#SBATCH --cpus-per-task=8\n"));
  EXPECT_THAT(s.array_script, HasSubstr("\n#SBATCH --mem=4M\n"));
  EXPECT_THAT(s.array_script, HasSubstr("\n#SBATCH --time=1-00:00:00\n"));
  EXPECT_THAT(s.array_script, HasSubstr("\n#SBATCH --partition=\"big mem\"\n"));
  EXPECT_THAT(s.array_script, HasSubstr("\n#SBATCH --account=geo\n"));
  EXPECT_THAT(s.merge_script, HasSubstr("\n#SBATCH --partition=\"big mem\"\n"));
  EXPECT_THAT(s.merge_script, HasSubstr("\n#SBATCH --mem=7M\n"));
  EXPECT_THAT(s.merge_script, HasSubstr("\n#SBATCH --cpus-per-task=8\n"));
  EXPECT_THAT(s.merge_script, ::testing::EndsWith(" -o /data/out --overwrite\n"));
  // Re-running some tiles from submit.sh keeps the throttle.
  EXPECT_THAT(s.submit_script, HasSubstr("${1:+--array=\"$1%4\"}"));
}

TEST(TilesSlurm, MemoryIsTheEstimatePlusAQuarterRoundedUpToMiB) {
  const auto mem_line = [](std::int64_t estimate) {
    const std::string s = slurm_scripts("/j", manifest(2, estimate), options()).array_script;
    const std::size_t at = s.find("--mem=");
    return at == std::string::npos ? std::string("(none)") : s.substr(at, s.find('\n', at) - at);
  };
  EXPECT_EQ(mem_line(4 << 20), "--mem=5M");
  EXPECT_EQ(mem_line(1), "--mem=1M");
  EXPECT_EQ(mem_line((4 << 20) + 1), "--mem=6M");
  EXPECT_EQ(mem_line(std::int64_t{8} << 30), "--mem=10240M");
  EXPECT_EQ(mem_line(-1), "(none)");  // no estimate: the cluster's default
  // The merge from its own estimate, never the tiles': a plan written before it had one gets no --mem line.
  const auto merge_mem_line = [](std::int64_t merge_estimate) {
    const std::string s = slurm_scripts("/j", manifest(2, 4 << 20, merge_estimate), options()).merge_script;
    const std::size_t at = s.find("--mem=");
    return at == std::string::npos ? std::string("(none)") : s.substr(at, s.find('\n', at) - at);
  };
  EXPECT_EQ(merge_mem_line(std::int64_t{8} << 30), "--mem=10240M");
  EXPECT_EQ(merge_mem_line(-1), "(none)");
}

TEST(TilesSlurm, PathsWithSpacesAndQuotesSurviveBashAndTheScriptsRun) {
  test::TempDir tmp;
  const std::string job = job_with(tmp, "job dir/it's \"1\" #a %b $c", manifest(3, 10 << 20));
  const std::string out = tmp / "out dir/o'k";
  fs::create_directories(tmp / "stub bin");
  const std::string stub = tmp / "stub bin/tin'opt", log = tmp / "calls.log";
  write_stub(stub, log);
  SlurmOptions o = options(out);
  o.tinopt = stub;
  o.max_parallel = 2;
  const std::vector<std::string> paths = write_slurm_scripts(job, o);
  ASSERT_EQ(paths, (std::vector<std::string>{job + "/slurm/tiles.sbatch", job + "/slurm/merge.sbatch",
                                             job + "/slurm/submit.sh"}));
  EXPECT_TRUE(fs::is_directory(job + "/slurm/logs"));
  EXPECT_NE(fs::status(paths[2]).permissions() & fs::perms::owner_exec, fs::perms::none);
  for (const std::string& p : paths) {
    const int rc = std::system(("bash -n " + shell_quote(p) + " 2>" + shell_quote(tmp / "n.err")).c_str());
    EXPECT_EQ(rc, 0) << p << ": " << test::read_file(tmp / "n.err");
  }

  // What sbatch reads: the log folder in double quotes, % doubled so it is not a file-name pattern.
  const std::string text = test::read_file(paths[0]);
  EXPECT_THAT(text, HasSubstr("\n#SBATCH --output=\"" + tmp.path.string() +
                              "/job dir/it's \\\"1\\\" #a %%b $c/slurm/logs/tile-%a.out\"\n"));

  // What bash runs: each path arrives as one argument, byte for byte.
  test::RunResult r = run_bash(paths[0], tmp, "", "SLURM_ARRAY_TASK_ID=1");
  ASSERT_EQ(r.status, 0) << r.err;
  r = run_bash(paths[1], tmp);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(test::read_file(log), "tiles\nrun\n" + job + "\n--tile\n1\n--\ntiles\nmerge\n" + job + "\n-o\n" + out + "\n--\n");

  // submit.sh with a stand-in sbatch: the array, then the merge depending on the array's job id.
  const std::string sbatch_log = tmp / "sbatch.log";
  write_stub(tmp / "stub bin/sbatch", sbatch_log,
             "n=$(grep -c -- '^--$' " + shell_quote(sbatch_log) + ")\n[ \"$n\" = 1 ] && echo '41;cluster' || echo 42\n");
  const std::string path_env = "PATH=" + shell_quote(tmp / "stub bin") + ":\"$PATH\"";
  r = run_bash(paths[2], tmp, "", path_env);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(test::read_file(sbatch_log),
            "--parsable\n" + paths[0] + "\n--\n--parsable\n--dependency=afterok:41\n" + paths[1] + "\n--\n");
  EXPECT_THAT(r.out, HasSubstr("tiles: job 41 (array 0-2%2)"));
  EXPECT_THAT(r.out, HasSubstr("merge: job 42"));
  // Only the failed tiles again: their ids become the array, with the same throttle.
  fs::remove(sbatch_log);
  r = run_bash(paths[2], tmp, "3,7", path_env);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_THAT(test::read_file(sbatch_log), ::testing::StartsWith("--parsable\n--array=3,7%2\n" + paths[0] + "\n--\n"));
  // Without sbatch, submit.sh says so.
  r = run_bash(paths[2], tmp, "", "PATH=/nonexistent");
  EXPECT_NE(r.status, 0);
  EXPECT_THAT(r.err, HasSubstr("sbatch not found"));
}

TEST(TilesSlurm, BadManifestsAreOneLineNamingTheFile) {
  test::TempDir tmp;
  const SlurmOptions o = options();
  const auto error_for = [&](const std::string& name, const std::string& text) {
    const std::string job = tmp / name;
    fs::create_directories(job);
    test::write_file(job + "/manifest.json", text);
    const std::string e = test::error_of([&] { write_slurm_scripts(job, o); });
    EXPECT_FALSE(fs::exists(job + "/slurm")) << name << ": scripts written despite " << e;
    return e;
  };
  const std::string m = tmp.path.string();
  EXPECT_EQ(test::error_of([&] { write_slurm_scripts(tmp / "nowhere", o); }),
            m + "/nowhere/manifest.json: no tiles manifest (write one with tinopt tiles plan)");
  EXPECT_EQ(error_for("json", "{\"format\": \"tinopt-tiles\",\n"), m + "/json/manifest.json: not valid JSON (byte 28)");
  EXPECT_EQ(error_for("format", R"({"format": "geojson", "version": 1, "tiles": [{"id": 0}]})"),
            m + "/format/manifest.json: not a tinopt-tiles manifest (\"format\" is not \"tinopt-tiles\")");
  EXPECT_EQ(error_for("array", "[1, 2]"),
            m + "/array/manifest.json: not a tinopt-tiles manifest (\"format\" is not \"tinopt-tiles\")");
  EXPECT_EQ(error_for("version", R"({"format": "tinopt-tiles", "version": 2, "tiles": [{"id": 0}]})"),
            m + "/version/manifest.json: tiles manifest version 2 is not supported (this tinopt reads version 1)");
  EXPECT_EQ(error_for("empty", R"({"format": "tinopt-tiles", "version": 1, "tiles": []})"),
            m + "/empty/manifest.json: the tiles manifest has no tiles: nothing to run");
  EXPECT_EQ(error_for("notiles", R"({"format": "tinopt-tiles", "version": 1})"),
            m + "/notiles/manifest.json: tiles manifest without a \"tiles\" array");
  EXPECT_EQ(error_for("ids", R"({"format": "tinopt-tiles", "version": 1, "tiles": [{"id": 0}, {"id": 2}]})"),
            m + "/ids/manifest.json: tiles[1] has no \"id\": 1 (the ids must be 0..N-1 in order, the Slurm array indices)");
  EXPECT_EQ(error_for("mem", R"({"format": "tinopt-tiles", "version": 1, "tiles": [{"id": 0}], "memory_per_tile_bytes": -5})"),
            m + "/mem/manifest.json: \"memory_per_tile_bytes\" is not a non-negative integer");
  EXPECT_EQ(error_for("merge-mem", R"({"format": "tinopt-tiles", "version": 1, "tiles": [{"id": 0}], "memory_merge_bytes": "4G"})"),
            m + "/merge-mem/manifest.json: \"memory_merge_bytes\" is not a non-negative integer");
  fs::create_directories(tmp / "folder/manifest.json");
  EXPECT_THAT(test::error_of([&] { write_slurm_scripts(tmp / "folder", o); }), HasSubstr("no tiles manifest"));
}

TEST(TilesSlurm, OptionsThatNoScriptCanHoldAreErrors) {
  const auto error_for = [](SlurmOptions o, const std::string& job = "/data/job") {
    return test::error_of([&] { slurm_scripts(job, manifest(2), o); });
  };
  SlurmOptions o = options("");
  EXPECT_EQ(error_for(o), "tinopt tiles slurm: no output folder for the merge (-o)");
  o = options();
  o.cpus = 0;
  EXPECT_EQ(error_for(o), "tinopt tiles slurm: --cpus must be at least 1, got 0");
  o = options();
  o.time_limit = "2h";
  EXPECT_EQ(error_for(o), "tinopt tiles slurm: --time '2h' is not a Slurm time (HH:MM:SS, MM, D-HH:MM, ...)");
  o = options();
  o.partition = "a\nb";
  EXPECT_EQ(error_for(o), "tinopt tiles slurm: the partition holds a line break, which no #SBATCH line can hold");
  EXPECT_EQ(error_for(options(), "/data/a\\b"),
            "/data/a\\b: a job folder with a backslash in its path cannot hold Slurm's log file names");
}

// A real Slurm: the generated scripts for 3 tiles with a stand-in tinopt, submitted by submit.sh.
// A Slurm controller to submit to: the running one, or a single-node one started here (bench/slurm-local.sh,
// root only) and stopped at the end. Skips with a message when neither can be had.
class LocalSlurm {
 public:
  LocalSlurm() {
    if (std::system("command -v sbatch >/dev/null 2>&1") != 0) {
      why_ = "sbatch not found (apt-get install slurm-wlm)";
      return;
    }
    if (std::system("timeout 20 sinfo -h >/dev/null 2>&1") == 0) {
      ok_ = true;
      return;
    }
    const std::string script = std::string(TINOPT_SOURCE_DIR) + "/bench/slurm-local.sh";
    if (geteuid() == 0 && std::system(("timeout 120 bash '" + script + "' >/dev/null 2>&1").c_str()) == 0) {
      ok_ = started_ = true;
      return;
    }
    why_ = "no Slurm controller, and bench/slurm-local.sh could not start one here (it needs root)";
  }
  ~LocalSlurm() {
    if (started_) std::system(("bash '" + std::string(TINOPT_SOURCE_DIR) + "/bench/slurm-local.sh' stop >/dev/null 2>&1").c_str());
  }
  bool ok() const { return ok_; }
  const std::string& why() const { return why_; }

 private:
  bool ok_ = false, started_ = false;
  std::string why_;
};

// Waits up to `seconds` for `path` to exist.
bool wait_for(const std::string& path, int seconds) {
  const auto t0 = std::chrono::steady_clock::now();
  while (!fs::exists(path) && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(seconds))
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
  return fs::exists(path);
}

TEST(TilesSlurm, SubmitsToARealController) {
  const LocalSlurm slurm;
  if (!slurm.ok()) GTEST_SKIP() << slurm.why();
  test::TempDir tmp;
  const std::string job = job_with(tmp, "job 'q'", manifest(3, 10 << 20));
  const std::string stub = tmp / "tinopt-stub";
  // A tile writes ran-ID after a moment; the merge writes how many tiles had finished when it started.
  test::write_file(stub,
                   "#!/bin/bash\nset -eu\ncase $2 in\n"
                   "  run) sleep 1; echo \"$5\" >\"$3/ran-$5.tmp\"; mv \"$3/ran-$5.tmp\" \"$3/ran-$5\" ;;\n"
                   "  merge) ls \"$3\" | grep -c '^ran-[0-9]*$' >\"$3/merged.tmp\"; mv \"$3/merged.tmp\" \"$3/merged\" ;;\n"
                   "esac\n");
  fs::permissions(stub, fs::perms::owner_all);
  SlurmOptions o = options(tmp / "out");
  o.tinopt = stub;
  o.cpus = 1;
  o.time_limit = "00:05:00";
  const std::vector<std::string> paths = write_slurm_scripts(job, o);
  const test::RunResult r = run_bash(paths[2], tmp);
  ASSERT_EQ(r.status, 0) << r.err;
  ASSERT_THAT(r.out, HasSubstr("merge: job ")) << r.out;

  const auto t0 = std::chrono::steady_clock::now();
  while (!fs::exists(job + "/merged") && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(120))
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
  std::string logs;
  for (const auto& e : fs::directory_iterator(job + "/slurm/logs"))
    logs += e.path().filename().string() + ": " + test::read_file(e.path().string()) + "\n";
  ASSERT_TRUE(fs::exists(job + "/merged")) << "no merge after 120 s; submit.sh said:\n" << r.out << logs;
  for (int i = 0; i < 3; ++i) EXPECT_EQ(test::read_file(job + "/ran-" + std::to_string(i)), std::to_string(i) + "\n");
  EXPECT_EQ(test::read_file(job + "/merged"), "3\n") << "the merge started before every tile had finished";
  EXPECT_TRUE(fs::exists(job + "/slurm/logs/tile-2.out")) << logs;

  // The real thing: tinopt tiles plan, tiles slurm --submit, and the merged outputs appear.
  std::string points;
  for (int j = 0; j < 30; ++j)
    for (int i = 0; i < 30; ++i)
      points += std::to_string(i * 1.01 + 0.37 * (j % 3)) + " " + std::to_string(j * 0.99) + " " +
                std::to_string(0.1 * i + 0.05 * j * j / 30.0) + "\n";
  test::write_file(tmp / "p.xyz", points);
  const std::string real = tmp / "real job";
  const test::RunResult plan = test::run_tinopt(
      "tiles plan '" + tmp / "p.xyz" + "' -o '" + real + "' --tile-size 12 --strategy greedy -q", tmp);
  ASSERT_EQ(plan.status, 0) << plan.err;
  const test::RunResult submit =
      test::run_tinopt("tiles slurm '" + real + "' -o '" + tmp / "real out" + "' --cpus 1 --time 00:05:00 --submit", tmp);
  ASSERT_EQ(submit.status, 0) << submit.err;
  EXPECT_TRUE(wait_for(tmp / "real out/report.json", 180)) << submit.out << submit.err;
}

}  // namespace
}  // namespace tinopt
