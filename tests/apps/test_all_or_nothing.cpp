// A command does all of its job or leaves nothing: Ctrl-C and kill, a full disk, an unwritable second
// output, two runs into one folder.
#include <gtest/gtest.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/mount.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <algorithm>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include "core/error.h"
#include "io/tin_io.h"
#include "test_util.h"
#include "triangulate/delaunay.h"

namespace tinopt {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

const std::string kRoad = std::string(TINOPT_SOURCE_DIR) + "/testdata/road.xyz";

// Starts tinopt with SIGINT/SIGTERM at their defaults (a shell's background jobs ignore SIGINT).
pid_t spawn(const std::vector<std::string>& args, const std::string& log) {
  const pid_t pid = fork();
  if (pid == 0) {
    signal(SIGINT, SIG_DFL);
    signal(SIGTERM, SIG_DFL);
    const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    dup2(fd, 1);
    dup2(fd, 2);
    std::vector<char*> argv{const_cast<char*>(TINOPT_EXE)};
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(TINOPT_EXE, argv.data());
    _exit(127);
  }
  return pid;
}

int wait_for(pid_t pid) {
  int status = 0;
  waitpid(pid, &status, 0);
  return status;
}

std::vector<std::string> names_in(const fs::path& dir) {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(dir)) out.push_back(e.path().filename().string());
  std::sort(out.begin(), out.end());
  return out;
}

// A staging folder of ours with at least one file in it, or "".
std::string busy_staging(const fs::path& dir) {
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (e.path().filename().string().rfind(".tinopt-staging.", 0) == 0 && !fs::is_empty(e.path(), ec))
      return e.path().string();
  return "";
}

// Random points, enough that a run spends seconds in its stages.
std::string big_input(const test::TempDir& tmp) {
  std::string text;
  char line[96];
  for (const Vec3& p : test::random_points(300000, 11, 1000)) {
    std::snprintf(line, sizeof line, "%.6f %.6f %.6f\n", p.x, p.y, p.z);
    text += line;
  }
  test::write_file(tmp / "big.xyz", text);
  return tmp / "big.xyz";
}

class Interrupted : public ::testing::TestWithParam<int> {};

// The signal comes while files are staged: they go, the old outputs (--overwrite) stay as they were, and
// the exit status is the signal's (a shell shows 130 for SIGINT, 143 for SIGTERM).
TEST_P(Interrupted, RunLeavesOnlyWhatWasThere) {
  const int sig = GetParam();
  test::TempDir tmp;
  const std::string input = big_input(tmp);
  const fs::path out = tmp.path / "out";
  fs::create_directory(out);
  test::write_file((out / "delaunay.ply").string(), "old output");
  test::write_file((out / "notes.txt").string(), "mine");
  const pid_t pid = spawn({"run", input, "-o", out.string(), "--overwrite", "--strategy", "none", "-q"}, tmp / "log");
  std::string staging;
  for (auto t0 = std::chrono::steady_clock::now(); staging.empty() && std::chrono::steady_clock::now() - t0 < 120s;)
    if (staging = busy_staging(out); staging.empty()) std::this_thread::sleep_for(2ms);
  ASSERT_FALSE(staging.empty()) << "the run never staged a file";
  kill(pid, sig);
  const int status = wait_for(pid);
  ASSERT_TRUE(WIFSIGNALED(status)) << test::read_file(tmp / "log");
  EXPECT_EQ(WTERMSIG(status), sig);
  EXPECT_EQ(names_in(out), (std::vector<std::string>{"delaunay.ply", "notes.txt"}));
  EXPECT_EQ(test::read_file((out / "delaunay.ply").string()), "old output");
}

// A single-file writer: the temporary GeoTIFF goes.
TEST_P(Interrupted, RasterizeLeavesNoTemporary) {
  const int sig = GetParam();
  test::TempDir tmp;
  ASSERT_EQ(test::run_tinopt("triangulate '" + kRoad + "' -o '" + (tmp / "t.ply") + "' -q", tmp).status, 0);
  const fs::path out = tmp.path / "out";
  fs::create_directory(out);
  const pid_t pid = spawn({"rasterize", tmp / "t.ply", "-o", (out / "dem.tif").string(), "--res", "0.02", "-q"}, tmp / "log");
  bool seen = false;
  for (auto t0 = std::chrono::steady_clock::now(); !seen && std::chrono::steady_clock::now() - t0 < 60s;) {
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(out, ec)) seen = seen || fs::file_size(e.path(), ec) > 0;
    if (!seen) std::this_thread::sleep_for(2ms);
  }
  ASSERT_TRUE(seen) << "no temporary file appeared";
  kill(pid, sig);
  const int status = wait_for(pid);
  ASSERT_TRUE(WIFSIGNALED(status)) << test::read_file(tmp / "log");
  EXPECT_EQ(WTERMSIG(status), sig);
  EXPECT_TRUE(fs::is_empty(out)) << names_in(out).front();
}

// tiles plan: interrupted while it cuts the points, it leaves no half job behind (no manifest, no tiles,
// no work folder), so nothing can take the folder for a job.
TEST_P(Interrupted, TilesPlanLeavesNoHalfJob) {
  const int sig = GetParam();
  test::TempDir tmp;
  const std::string input = big_input(tmp);
  const fs::path job = tmp.path / "job";
  const pid_t pid = spawn({"tiles", "plan", input, "-o", job.string(), "--tile-size", "40", "-q"}, tmp / "log");
  bool seen = false;
  for (auto t0 = std::chrono::steady_clock::now(); !seen && std::chrono::steady_clock::now() - t0 < 60s;) {
    std::error_code ec;
    seen = fs::exists(job / ".plan" / "points.bin", ec) && fs::file_size(job / ".plan" / "points.bin", ec) > 0;
    if (!seen) std::this_thread::sleep_for(1ms);
  }
  ASSERT_TRUE(seen) << "the plan never spilled a point";
  kill(pid, sig);
  const int status = wait_for(pid);
  ASSERT_TRUE(WIFSIGNALED(status)) << test::read_file(tmp / "log");
  EXPECT_EQ(WTERMSIG(status), sig);
  EXPECT_TRUE(fs::is_empty(job)) << names_in(job).front();
}

INSTANTIATE_TEST_SUITE_P(Signals, Interrupted, ::testing::Values(SIGINT, SIGTERM),
                         [](const auto& info) { return std::string(info.param == SIGINT ? "SIGINT" : "SIGTERM"); });

// Two runs into one folder at once: one writes its complete set, the other fails on the lock and leaves it.
TEST(ConcurrentRuns, OneWinsTheOtherFailsCleanly) {
  test::TempDir tmp;
  const std::string out = tmp / "out";
  const pid_t a = spawn({"run", kRoad, "-o", out, "--no-html", "--strategy", "greedy", "--overwrite", "-q"}, tmp / "a.log");
  const pid_t b = spawn({"run", kRoad, "-o", out, "--no-html", "--strategy", "greedy", "--overwrite", "-q"}, tmp / "b.log");
  const int sa = wait_for(a), sb = wait_for(b);
  ASSERT_TRUE(WIFEXITED(sa) && WIFEXITED(sb));
  const int ok = (WEXITSTATUS(sa) == 0) + (WEXITSTATUS(sb) == 0);
  ASSERT_EQ(ok, 1) << test::read_file(tmp / "a.log") << test::read_file(tmp / "b.log");
  const std::string loser = test::read_file(WEXITSTATUS(sa) == 0 ? tmp / "b.log" : tmp / "a.log");
  EXPECT_EQ(loser, "tinopt: error: " + out + ": another tinopt run is writing here\n");
  EXPECT_EQ(names_in(out), (std::vector<std::string>{"contours-delaunay.dbf", "contours-delaunay.shp",
                                                      "contours-delaunay.shx", "contours-optimized.dbf",
                                                      "contours-optimized.shp", "contours-optimized.shx",
                                                      "delaunay.ply", "optimized.ply", "report.json"}));
}

// optimize writes its TIN only when the report can be written too, and checks both before the work.
TEST(AllOrNothing, OptimizeWithAnUnwritableReportFolderWritesNothing) {
  test::TempDir tmp;
  ASSERT_EQ(test::run_tinopt("triangulate '" + kRoad + "' -o '" + (tmp / "in.ply") + "' -q", tmp).status, 0);
  fs::create_directory(tmp.path / "ro");
  test::SmallDisk ro(tmp / "ro", "ro,size=64k");  // root writes through chmod; a read-only mount stops it too
  if (!ro.error.empty()) chmod((tmp / "ro").c_str(), 0555);
  if (!ro.error.empty() && geteuid() == 0) GTEST_SKIP() << "cannot mount a read-only tmpfs: " << ro.error;
  const test::RunResult r = test::run_tinopt(
      "optimize '" + (tmp / "in.ply") + "' -o '" + (tmp / "out.ply") + "' --report '" + (tmp / "ro/rep.json") + "'", tmp);
  EXPECT_EQ(r.status, 1);
  EXPECT_EQ(r.err.rfind("tinopt: error: " + (tmp / "ro/rep.json") + ": ", 0), 0u) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_FALSE(fs::exists(tmp / "out.ply"));
  for (const std::string& n : names_in(tmp.path)) EXPECT_NE(n.rfind(".tinopt", 0), 0u) << n;
}

TEST(AllOrNothing, OptimizeWritesTheTinAndTheReportTogether) {
  test::TempDir tmp;
  ASSERT_EQ(test::run_tinopt("triangulate '" + kRoad + "' -o '" + (tmp / "in.ply") + "' -q", tmp).status, 0);
  fs::create_directory(tmp.path / "rep");
  const test::RunResult r = test::run_tinopt("optimize '" + (tmp / "in.ply") + "' --strategy greedy -o '" +
                                                 (tmp / "out.ply") + "' --report '" + (tmp / "rep/r.json") + "' -q",
                                             tmp);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_GT(fs::file_size(tmp / "out.ply"), 0u);
  EXPECT_NE(test::read_file(tmp / "rep/r.json").find("\"strategy\""), std::string::npos);
  EXPECT_EQ(names_in(tmp.path / "rep"), std::vector<std::string>{"r.json"});
}

// A full disk: a clear one-line error naming the file, and no partial output.
TEST(FullDisk, EveryWriterFailsCleanly) {
  test::TempDir tmp;
  ASSERT_EQ(test::run_tinopt("triangulate '" + kRoad + "' -o '" + (tmp / "t.ply") + "' -q", tmp).status, 0);
  test::SmallDisk disk(tmp / "disk", "size=256k");
  if (!disk.error.empty()) GTEST_SKIP() << "cannot mount a small tmpfs here: " << disk.error;
  const std::string d = disk.dir;
  for (const std::string& cmd :
       {"triangulate '" + kRoad + "' -o '" + d + "/t.xml'", "triangulate '" + kRoad + "' -o '" + d + "/t.ply' --ascii",
        "rasterize '" + (tmp / "t.ply") + "' --res 0.05 -o '" + d + "/dem.tif'",
        "contour '" + (tmp / "t.ply") + "' -i 0.05 -o '" + d + "/c.gpkg'",
        "contour '" + (tmp / "t.ply") + "' -i 0.05 -o '" + d + "/c.shp'",
        "render '" + (tmp / "t.ply") + "' --size 4000 -o '" + d + "/m.png'",
        "run '" + kRoad + "' --strategy none -o '" + d + "/run'"}) {
    const test::RunResult r = test::run_tinopt(cmd + " -q", tmp);
    EXPECT_EQ(r.status, 1) << cmd;
    EXPECT_EQ(r.err.rfind("tinopt: error: " + d + "/", 0), 0u) << cmd << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    std::vector<std::string> left = names_in(d);
    std::erase(left, "run");  // run creates its folder; it must be empty
    EXPECT_TRUE(left.empty()) << cmd << ": " << left.front();
    if (fs::exists(d + "/run")) {
      EXPECT_TRUE(fs::is_empty(d + "/run")) << names_in(d + "/run").front();
    }
  }
}

// An output that is a link to /dev/full: refused (renaming over it would replace the link, writing into
// it cannot succeed), and the device is left as it was.
TEST(FullDisk, ADeviceIsNotAnOutput) {
  test::TempDir tmp;
  fs::create_symlink("/dev/full", tmp.path / "t.ply");
  const test::RunResult r = test::run_tinopt("triangulate '" + kRoad + "' -o '" + (tmp / "t.ply") + "' --overwrite", tmp);
  EXPECT_EQ(r.status, 1);
  EXPECT_EQ(r.err, "tinopt: error: " + (tmp / "t.ply") + ": output exists and is not a regular file\n");
  EXPECT_TRUE(fs::is_symlink(tmp.path / "t.ply"));
  struct stat st {};
  ASSERT_EQ(stat("/dev/full", &st), 0);
  EXPECT_TRUE(S_ISCHR(st.st_mode));
}

// The stream writers see ENOSPC: every TIN format written to /dev/full throws.
TEST(FullDisk, TinStreamsReportTheFailedWrite) {
  std::vector<Vec3> pts = test::random_points(20000, 3);
  for (TinFormat f : {TinFormat::Ply, TinFormat::Obj, TinFormat::Off, TinFormat::LandXml}) {
    std::ofstream out("/dev/full", std::ios::binary);
    ASSERT_TRUE(out.is_open());
    Tin t = triangulate(pts).tin;
    EXPECT_THROW(write_tin(t, out, f), Error) << static_cast<int>(f);
  }
}

}  // namespace
}  // namespace tinopt
