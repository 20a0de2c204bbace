// tinopt tiles slurm, end to end: the scripts it writes for a hand-written manifest, --submit, its errors.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>

#include "pipeline/tiles_slurm.h"
#include "test_util.h"

namespace tinopt {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

const char* kManifest = R"({"format": "tinopt-tiles", "version": 1, "points": 300,
  "memory_per_tile_bytes": 104857600, "memory_merge_bytes": 209715200, "tiles": [{"id": 0}, {"id": 1}, {"id": 2}]})";

// `tinopt ARGS` run from `cwd` with `env` before it (e.g. "PATH=/x").
test::RunResult run_in(const std::string& cwd, const std::string& env, const std::string& args, const test::TempDir& tmp) {
  return test::run_command("cd " + shell_quote(cwd) + " && " + env + " " + shell_quote(TINOPT_EXE) + " " + args, tmp);
}

TEST(TilesSlurmCli, WritesTheScriptsWithAbsolutePathsAndThisBinary) {
  test::TempDir tmp;
  fs::create_directories(tmp / "job");
  test::write_file(tmp / "job/manifest.json", kManifest);
  const test::RunResult r = run_in(tmp.path.string(), "", "tiles slurm job -o out --mem 300 --max-parallel 2", tmp);
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string job = tmp / "job";
  EXPECT_EQ(r.out, job + "/slurm/tiles.sbatch\n" + job + "/slurm/merge.sbatch\n" + job + "/slurm/submit.sh\n" +
                       "submit with: bash " + job + "/slurm/submit.sh\n");
  const std::string tiles = test::read_file(job + "/slurm/tiles.sbatch");
  EXPECT_THAT(tiles, HasSubstr("\n#SBATCH --array=0-2%2\n"));
  EXPECT_THAT(tiles, HasSubstr("\n#SBATCH --mem=300M\n"));
  // The jobs call the binary that wrote them, whatever the folder they start in.
  const std::string self = fs::canonical(TINOPT_EXE).string();
  EXPECT_THAT(tiles, HasSubstr("\nexec " + shell_quote(self) + " tiles run " + job + " --tile \"$SLURM_ARRAY_TASK_ID\"\n"));
  const std::string merge = test::read_file(job + "/slurm/merge.sbatch");
  EXPECT_THAT(merge, HasSubstr("\nexec " + shell_quote(self) + " tiles merge " + job + " -o " + (tmp / "out") + "\n"));
  EXPECT_THAT(merge, HasSubstr("\n#SBATCH --mem=250M\n"));  // --mem is the tiles'; the merge has its estimate + 25 %

  const test::RunResult given = run_in(tmp.path.string(), "", "tiles slurm job -o out --merge-mem 900", tmp);
  ASSERT_EQ(given.status, 0) << given.err;
  EXPECT_THAT(test::read_file(job + "/slurm/merge.sbatch"), HasSubstr("\n#SBATCH --mem=900M\n"));
  EXPECT_THAT(test::read_file(job + "/slurm/tiles.sbatch"), HasSubstr("\n#SBATCH --mem=125M\n"));
}

TEST(TilesSlurmCli, SubmitRunsSubmitShOrSaysThatSbatchIsMissing) {
  test::TempDir tmp;
  fs::create_directories(tmp / "job");
  test::write_file(tmp / "job/manifest.json", kManifest);
  test::RunResult r = run_in(tmp.path.string(), "PATH=/nonexistent", "tiles slurm job -o out --submit", tmp);
  EXPECT_EQ(r.status, 1);
  EXPECT_EQ(r.err, "tinopt: error: --submit: sbatch is not on PATH; run on a machine with Slurm's commands, or leave "
                   "out --submit to write the scripts only\n");
  EXPECT_FALSE(fs::exists(tmp / "job/slurm"));

  fs::create_directories(tmp / "bin");
  test::write_file(tmp / "bin/sbatch", "#!/bin/bash\necho \"$*\" >>\"$(dirname \"$0\")/calls\"\necho 77\n");
  fs::permissions(tmp / "bin/sbatch", fs::perms::owner_all);
  r = run_in(tmp.path.string(), "PATH=" + shell_quote(tmp / "bin") + ":/usr/bin:/bin", "tiles slurm job -o out --submit", tmp);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("tiles: job 77 (array 0-2)\nmerge: job 77, after every tile succeeded\n"));
  EXPECT_THAT(test::read_file(tmp / "bin/calls"), HasSubstr("--parsable --dependency=afterok:77 "));

  // A failing sbatch fails the command.
  test::write_file(tmp / "bin/sbatch", "#!/bin/bash\necho 'sbatch: error: invalid partition' >&2\nexit 1\n");
  r = run_in(tmp.path.string(), "PATH=" + shell_quote(tmp / "bin") + ":/usr/bin:/bin", "tiles slurm job -o out --submit", tmp);
  EXPECT_EQ(r.status, 1);
  EXPECT_THAT(r.err, HasSubstr("sbatch: error: invalid partition\n"));
  EXPECT_THAT(r.err, HasSubstr("tinopt: error: " + (tmp / "job/slurm/submit.sh") + ": submitting failed (exit 1)\n"));
}

TEST(TilesSlurmCli, ErrorsAreOneLine) {
  test::TempDir tmp;
  fs::create_directories(tmp / "job");
  test::write_file(tmp / "job/manifest.json", R"({"format": "tinopt-tiles", "version": 1, "tiles": []})");
  test::RunResult r = run_in(tmp.path.string(), "", "tiles slurm job -o out", tmp);
  EXPECT_EQ(r.status, 1);
  EXPECT_EQ(r.err, "tinopt: error: " + (tmp / "job/manifest.json") + ": the tiles manifest has no tiles: nothing to run\n");
  r = run_in(tmp.path.string(), "", "tiles slurm job", tmp);  // -o is required
  EXPECT_NE(r.status, 0);
  EXPECT_THAT(r.err, HasSubstr("--output is required"));
  r = run_in(tmp.path.string(), "", "tiles slurm job -o out --cpus 0", tmp);
  EXPECT_NE(r.status, 0);
  r = run_in(tmp.path.string(), "", "tiles", tmp);  // the group needs a subcommand
  EXPECT_NE(r.status, 0);
}

}  // namespace
}  // namespace tinopt
