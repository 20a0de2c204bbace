// The stages the commands share (pipeline/stages.h): what they report, and the errors that name the inputs.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/error.h"
#include "crs/crs.h"
#include "pipeline/run_pipeline.h"
#include "pipeline/stages.h"
#include "test_util.h"

namespace tinopt {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;

std::string error_of(const std::vector<std::string>& inputs) {
  try {
    points_to_tin(inputs, {}, {}, {});
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(Stages, TriangulationErrorsNameTheInputFiles) {
  test::TempDir tmp;
  const std::string one = tmp / "one.xyz", two = tmp / "two.xyz", line = tmp / "line.xyz", more = tmp / "more.xyz";
  test::write_file(one, "1 1 5\n1 1 6\n1 1 7\n");
  test::write_file(two, "0 0 1\n5 0 2\n");
  test::write_file(line, "0 0 1\n1 1 2\n2 2 3\n3 3 4\n");
  test::write_file(more, "1 1 8\n");
  EXPECT_EQ(error_of({one}), one + ": need at least 3 distinct points to triangulate, got 1 (after merging 2 duplicates)");
  EXPECT_EQ(error_of({two}), two + ": need at least 3 points to triangulate, got 2");
  EXPECT_THAT(error_of({line}), StartsWith(line + ": all 4 distinct points are collinear"));
  // Among several inputs every one is named, since the failure is about all of them together.
  EXPECT_EQ(error_of({one, more}), one + ", " + more + ": need at least 3 distinct points to triangulate, got 1 (after merging 3 duplicates)");
}

TEST(Stages, ReadingReportsDropsWarningsAndEachStep) {
  test::TempDir tmp;
  const std::string f = tmp / "pts.xyz";
  test::write_file(f, "0 0 1\n10 0 2\n0 10 3\n10 10 4\n");
  std::vector<std::string> messages, warnings, steps;
  int closed = 0;
  StageHooks hooks;
  hooks.message = [&](const std::string& s) { messages.push_back(s); };
  hooks.warning = [&](const std::string& s) { warnings.push_back(s); };
  hooks.progress = [&](const std::string& label) {
    steps.push_back(label);
    return ProgressFn{};
  };
  hooks.step_done = [&] { ++closed; };
  const PointsTin p = points_to_tin({f}, {}, {}, {}, hooks);
  EXPECT_EQ(steps, (std::vector<std::string>{"Reading points", "Triangulating"}));
  EXPECT_EQ(closed, 2);
  EXPECT_TRUE(warnings.empty());
  EXPECT_TRUE(messages.empty());  // nothing dropped, no CRS, no frame
  EXPECT_EQ(p.read.points, 4u);
  EXPECT_EQ(p.triangulation.tin.triangles.size(), 2u);
  EXPECT_TRUE(p.original.empty());  // kept for lon/lat only
}

TEST(Stages, LonLatPointsComeBackBitForBit) {
  test::TempDir tmp;
  const std::string f = tmp / "lonlat.xyz";
  test::write_file(f, "8.1000001 47.3 400\n8.1010003 47.3 410\n8.1 47.3010007 420\n8.1012 47.3011 430\n");
  PointReadOptions read;
  read.crs = "EPSG:4326";
  std::vector<std::string> messages;
  StageHooks hooks;
  hooks.message = [&](const std::string& s) { messages.push_back(s); };
  PointsTin p = points_to_tin({f}, read, {}, {}, hooks);
  ASSERT_TRUE(p.frame.geographic);
  ASSERT_FALSE(messages.empty());  // the frame says where it triangulated
  EXPECT_GT(std::abs(p.triangulation.tin.vertices[0].x), 1000);  // metres in the frame
  const Tin out = tin_for_output(p, p.triangulation.tin);
  ASSERT_EQ(out.vertices.size(), 4u);
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(out.vertices[i].x, p.original[i].x) << i;
    EXPECT_EQ(out.vertices[i].y, p.original[i].y) << i;
  }
  EXPECT_TRUE(crs_is_geographic(out.crs));
}

TEST(Stages, AFramedTinGetsItsOriginalVerticesBack) {
  Tin tin;
  tin.vertices = {{0.1, 0.2, 1.0 / 3}, {10, 0, 2}, {0, 10, 3}};
  tin.triangles = {{0, 1, 2}};
  const FramedTin framed = tin_into_frame(tin, {});
  Tin changed = framed.tin;
  changed.vertices[0].z = 99;  // whatever the stage did to the frame's vertices, the originals come back
  const Tin out = tin_for_output(framed, changed);
  EXPECT_EQ(out.vertices[0].z, 1.0 / 3);
  EXPECT_EQ(out.triangles, tin.triangles);
  try {
    tin_for_output(framed, changed, crs_from_user_input("EPSG:32632"));
    FAIL() << "a target CRS without a source CRS must fail";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("--t_srs needs the TIN's CRS"));
  }
}

TEST(StagesMemory, WhatTheCommandHoldsCountsAgainstItsNeed) {
  std::vector<std::string> warnings;
  std::uint64_t available = 700'000'000;
  StageHooks hooks;
  hooks.warning = [&](const std::string& s) { warnings.push_back(s); };
  hooks.memory_available = [&]() -> std::optional<std::uint64_t> { return available; };
  const MemoryNeed need{"tinopt test", 1000, 0};
  warn_if_memory_short(hooks, "in.xyz", 1'000'000, 400'000'000, need);  // 0.6 GB to come, 0.7 left
  EXPECT_TRUE(warnings.empty());
  available = 500'000'000;
  warn_if_memory_short(hooks, "in.xyz", 1'000'000, 400'000'000, need);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_EQ(warnings[0],
            "in.xyz: tinopt test of 1000000 points needs about 0.60 GB (its estimate: 1000 bytes a point, less what it "
            "holds now), and 0.50 GB are available here: it may be killed for lack of memory (free some, or run it on "
            "a larger machine)");
  warn_if_memory_short(hooks, "in.xyz", 1'000'000, 2'000'000'000, need);  // holds more than its estimate
  warn_if_memory_short(hooks, "in.xyz", 1'000'000, 0, {});                // no command, no check
  hooks.memory_available = [] { return std::optional<std::uint64_t>{}; };  // nothing known
  warn_if_memory_short(hooks, "in.xyz", 1'000'000, 0, need);
  EXPECT_EQ(warnings.size(), 1u);
}

TEST(StagesMemory, RunWarnsAfterReadingAndBeforeTriangulatingWhenItWillNotFit) {
  test::TempDir tmp;
  const std::string f = std::string(TINOPT_SOURCE_DIR) + "/testdata/road.xyz";
  std::vector<std::string> events;
  std::uint64_t available = 10'000'000;
  RunHooks hooks;
  hooks.warning = [&](const std::string& s) { events.push_back("warning: " + s); };
  hooks.progress = [&](const std::string& label) {
    events.push_back("step: " + label);
    return ProgressFn{};
  };
  hooks.memory_available = [&]() -> std::optional<std::uint64_t> { return available; };
  RunOptions o;
  o.inputs = {f};
  o.outdir = tmp / "out";
  o.optimize.strategy = Strategy::Greedy;
  o.html = false;
  const RunResult r = run_pipeline(o, hooks);
  const auto warning = std::find_if(events.begin(), events.end(), [](const std::string& e) { return e.rfind("warning: ", 0) == 0; });
  ASSERT_NE(warning, events.end());
  const std::size_t points = r.report.at("input").at("points_read").get<std::size_t>();
  EXPECT_THAT(*warning, StartsWith("warning: " + f + ": tinopt run of " + std::to_string(points) + " points needs about 0.07 GB"));
  EXPECT_THAT(*warning, HasSubstr("0.01 GB are available here"));
  EXPECT_THAT(*warning, HasSubstr("or in tiles: tinopt tiles plan"));
  // Read, then the warning, then the long work; and the run goes on: a warning, not a refusal.
  EXPECT_EQ(warning[-1], "step: Reading points");
  EXPECT_EQ(warning[1], "step: Triangulating");
  EXPECT_EQ(std::count_if(events.begin(), events.end(), [](const std::string& e) { return e.rfind("warning: ", 0) == 0; }), 1);
  EXPECT_TRUE(std::filesystem::exists(tmp / "out/report.json"));
  // With room to spare, or on its own (the command line's hooks), it says nothing.
  available = std::uint64_t{1} << 40;
  events.clear();
  o.overwrite = true;
  run_pipeline(o, hooks);
  EXPECT_EQ(std::count_if(events.begin(), events.end(), [](const std::string& e) { return e.rfind("warning: ", 0) == 0; }), 0);
}

}  // namespace
}  // namespace tinopt
