// OutputDir: all files of a job appear at once, or none does.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "core/error.h"
#include "io/output_dir.h"
#include "test_util.h"

namespace tinopt {
namespace {

namespace fs = std::filesystem;

std::size_t entries(const fs::path& dir) {
  std::size_t n = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++n;
  return n;
}

TEST(OutputDir, FilesAppearOnlyOnCommit) {
  test::TempDir tmp;
  const fs::path dir = tmp.path / "out" / "nested";
  {
    OutputDir out(dir.string(), false);
    test::write_file(out.staged("a.ply"), "a");
    test::write_file(out.staged("b.shp"), "b");
    EXPECT_FALSE(fs::exists(out.final_path("a.ply")));
    const std::vector<std::string> files = out.commit();
    ASSERT_EQ(files.size(), 2u);
    EXPECT_EQ(files[0], (dir / "a.ply").string());
  }
  EXPECT_EQ(test::read_file((dir / "b.shp").string()), "b");
  EXPECT_EQ(entries(dir), 2u);  // the staging folder is gone
}

TEST(OutputDir, AnErrorMidwayLeavesNoFinalFile) {
  test::TempDir tmp;
  const fs::path dir = tmp.path / "out";
  try {
    OutputDir out(dir.string(), false);
    test::write_file(out.staged("delaunay.ply"), "x");
    throw Error("corrupt input found late");
  } catch (const Error&) {
  }
  ASSERT_TRUE(fs::is_directory(dir));
  EXPECT_EQ(entries(dir), 0u);
}

TEST(OutputDir, NonEmptyNeedsOverwriteAndStaleSidecarsGo) {
  test::TempDir tmp;
  const fs::path dir = tmp.path;
  test::write_file((dir / "contours.prj").string(), "old crs");
  test::write_file((dir / "contours.shp").string(), "old");
  test::write_file((dir / "keep.txt").string(), "mine");
  EXPECT_THROW(OutputDir(dir.string(), false), Error);
  OutputDir out(dir.string(), true);
  test::write_file(out.staged("contours.shp"), "new");
  out.commit();
  EXPECT_EQ(test::read_file((dir / "contours.shp").string()), "new");
  EXPECT_FALSE(fs::exists(dir / "contours.prj"));  // would describe the old file
  EXPECT_TRUE(fs::exists(dir / "keep.txt"));
}

TEST(OutputDir, StagingOfAKilledRunIsNotContentAndIsRemoved) {
  test::TempDir tmp;
  const fs::path dir = tmp.path;
  // pid 2^22 + 1 is above Linux's pid_max limit, so no process has it.
  const fs::path stale = dir / ".tinopt-staging.4194305";
  fs::create_directory(stale);
  test::write_file((stale / "delaunay.ply").string(), "half");
  OutputDir out(dir.string(), false);  // only a stale staging folder: counts as empty
  EXPECT_FALSE(fs::exists(stale));
}

TEST(OutputDir, AFileInTheWayIsAnError) {
  test::TempDir tmp;
  const fs::path file = tmp.path / "out";
  test::write_file(file.string(), "x");
  try {
    OutputDir out(file.string(), true);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("not a folder"), std::string::npos);
  }
}

// The old set {a.shp a.dbf a.prj} replaced by {a.shp a.dbf}: whichever rename fails, the folder holds the
// complete old set afterwards, and once none fails, the complete new set.
TEST(OutputDir, AFailedRenameAtAnyStepLeavesTheOldSetComplete) {
  const std::vector<std::pair<std::string, std::string>> old_set{{"a.dbf", "old dbf"}, {"a.prj", "old prj"}, {"a.shp", "old shp"}};
  bool new_set_seen = false;
  for (int fail_at = 1; fail_at <= 6 && !new_set_seen; ++fail_at) {
    test::TempDir tmp;
    for (const auto& [name, text] : old_set) test::write_file(tmp / name, text);
    test::write_file(tmp / "keep.txt", "mine");
    OutputDir out(tmp.path.string(), true);
    test::write_file(out.staged("a.shp"), "new shp");
    test::write_file(out.staged("a.dbf"), "new dbf");
    fail_swap_rename_for_testing(fail_at);
    try {
      out.commit();
      new_set_seen = true;
      EXPECT_EQ(fail_at, 6) << "5 renames: 3 old out, 2 new in";
      EXPECT_EQ(test::read_file(tmp / "a.shp"), "new shp");
      EXPECT_EQ(test::read_file(tmp / "a.dbf"), "new dbf");
      EXPECT_FALSE(fs::exists(tmp / "a.prj"));
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("cannot move"), std::string::npos) << e.what();
      for (const auto& [name, text] : old_set) EXPECT_EQ(test::read_file(tmp / name), text) << name << " at " << fail_at;
    }
    fail_swap_rename_for_testing(0);
    EXPECT_EQ(test::read_file(tmp / "keep.txt"), "mine");
    for (const auto& e : fs::directory_iterator(tmp.path))  // no backup folder left
      EXPECT_EQ(e.path().filename().string().rfind(".tinopt-backup", 0), std::string::npos) << e.path();
  }
  EXPECT_TRUE(new_set_seen);
}

// A swap killed midway (SIGKILL, power loss) left its backup and manifest: the next writer puts the old set back.
TEST(OutputDir, TheNextWriterRollsBackASwapThatWasKilled) {
  test::TempDir tmp;
  const fs::path backup = tmp.path / ".tinopt-backup.4194305.dir";  // above pid_max: a dead process
  fs::create_directory(backup);
  test::write_file((backup / "a.shp").string(), "old shp");
  test::write_file((backup / ".tinopt-manifest").string(), "+a.cpg\n");
  test::write_file(tmp / "a.shp", "new shp");  // moved in before the kill
  test::write_file(tmp / "a.cpg", "new cpg");  // new, with no old version
  test::write_file(tmp / "a.dbf", "old dbf");  // not yet moved out
  OutputDir out(tmp.path.string(), true);
  EXPECT_EQ(test::read_file(tmp / "a.shp"), "old shp");
  EXPECT_EQ(test::read_file(tmp / "a.dbf"), "old dbf");
  EXPECT_FALSE(fs::exists(tmp / "a.cpg"));
  EXPECT_FALSE(fs::exists(backup));
}

TEST(OutputDir, ASecondWriterIntoTheSameFolderFails) {
  test::TempDir tmp;
  OutputDir first(tmp.path.string(), false);
  try {
    OutputDir second(tmp.path.string(), true);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), tmp.path.string() + ": another tinopt run is writing here");
  }
}

}  // namespace
}  // namespace tinopt
