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

}  // namespace
}  // namespace tinopt
