// End to end: the tinopt executable on the bundled testdata and on bad input.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "test_util.h"
#include "text_reader.h"

namespace tinopt {
namespace {

const std::string kRoad = std::string(TINOPT_SOURCE_DIR) + "/testdata/road.xyz";

TEST(Cli, VersionAndHelp) {
  test::TempDir tmp;
  auto r = test::run_tinopt("--version", tmp);
  EXPECT_EQ(r.status, 0);
  EXPECT_NE(r.out.find("tinopt "), std::string::npos);
  for (const char* cmd : {"triangulate", "stats"}) {
    r = test::run_tinopt(std::string(cmd) + " --help", tmp);
    EXPECT_EQ(r.status, 0) << cmd;
    EXPECT_NE(r.out.find("--"), std::string::npos) << cmd;
  }
  r = test::run_tinopt("", tmp);
  EXPECT_NE(r.status, 0);
}

TEST(Cli, TriangulatesTheRoadTerrainAndReportsStats) {
  test::TempDir tmp;
  const std::string out = tmp / "road.ply";
  auto r = test::run_tinopt("triangulate '" + kRoad + "' -o '" + out + "'", tmp);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("written to"), std::string::npos) << r.err;

  r = test::run_tinopt("stats --json '" + out + "'", tmp);
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  const PointCloud pts = read_text_points(kRoad, {});
  const std::size_t n = pts.points.size();
  EXPECT_EQ(j["vertices"].get<std::size_t>(), n);  // the generator writes no duplicate XY
  EXPECT_TRUE(j["validation"]["ok"].get<bool>()) << j["validation"].dump();
  EXPECT_EQ(j["validation"]["boundary_loops"].get<int>(), 1);
  const std::size_t faces = j["faces"], boundary = j["boundary_edges"], interior = j["interior_edges"];
  EXPECT_EQ(faces, 2 * n - 2 - boundary);           // Euler for a convex hull
  EXPECT_EQ(2 * interior + boundary, 3 * faces);    // every interior edge counted by two faces
  double zmin = 1e300, zmax = -1e300, xmin = 1e300, xmax = -1e300, ymin = 1e300, ymax = -1e300;
  for (const Vec3& p : pts.points) {
    zmin = std::min(zmin, p.z), zmax = std::max(zmax, p.z);
    xmin = std::min(xmin, p.x), xmax = std::max(xmax, p.x);
    ymin = std::min(ymin, p.y), ymax = std::max(ymax, p.y);
  }
  EXPECT_EQ(j["zmin"].get<double>(), zmin);
  EXPECT_EQ(j["zmax"].get<double>(), zmax);
  EXPECT_EQ(j["bbox"]["xmin"].get<double>(), xmin);
  EXPECT_EQ(j["bbox"]["ymax"].get<double>(), ymax);
  // The convex hull of points filling a rectangle covers nearly all of it; the 3D area exceeds the plan.
  const double box = (xmax - xmin) * (ymax - ymin), xy = j["xy_area"], surface = j["surface_area"];
  EXPECT_GT(xy, 0.98 * box);
  EXPECT_LE(xy, box * (1 + 1e-12));
  EXPECT_GT(surface, xy);

  r = test::run_tinopt("stats '" + out + "'", tmp);
  EXPECT_EQ(r.status, 0);
  EXPECT_NE(r.out.find("valid            yes"), std::string::npos) << r.out;
}

TEST(Cli, RefusesToReplaceAnOutputWithoutOverwrite) {
  test::TempDir tmp;
  const std::string out = tmp / "road.obj";
  test::write_file(out, "keep me");
  auto r = test::run_tinopt("triangulate -q '" + kRoad + "' -o '" + out + "'", tmp);
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.err.find("--overwrite"), std::string::npos) << r.err;
  EXPECT_EQ(test::read_file(out), "keep me");
  r = test::run_tinopt("triangulate -q '" + kRoad + "' -o '" + out + "' --overwrite", tmp);
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_NE(test::read_file(out).find("\nf "), std::string::npos);  // now a real OBJ
}

TEST(Cli, BadInputGivesOneLineErrorAndNoOutput) {
  test::TempDir tmp;
  const std::string in = tmp / "bad.xyz", out = tmp / "bad.ply";
  test::write_file(in, "1 2 3\n4 5 6\n7 eight 9\n");
  auto r = test::run_tinopt("triangulate '" + in + "' -o '" + out + "'", tmp);
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("bad.xyz:3:"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_FALSE(std::filesystem::exists(out));
  for (const auto& e : std::filesystem::directory_iterator(tmp.path))
    EXPECT_EQ(e.path().extension() == ".tmp", false) << e.path();
}

TEST(Cli, RejectsUnknownFormatsAndPolicies) {
  test::TempDir tmp;
  auto r = test::run_tinopt("triangulate '" + kRoad + "' -o '" + (tmp / "x.dwg") + "'", tmp);
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.err.find("x.dwg"), std::string::npos) << r.err;
  r = test::run_tinopt("triangulate '" + kRoad + "' -o '" + (tmp / "x.ply") + "' --duplicates last", tmp);
  EXPECT_NE(r.status, 0);
  r = test::run_tinopt("triangulate '" + (tmp / "missing.xyz") + "' -o '" + (tmp / "x.ply") + "'", tmp);
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("missing.xyz"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(tmp / "x.ply"));
}

TEST(Cli, CollinearInputIsAClearError) {
  test::TempDir tmp;
  const std::string in = tmp / "line.csv";
  test::write_file(in, "x,y,z\n0,0,1\n1,1,2\n2,2,3\n3,3,4\n");
  auto r = test::run_tinopt("triangulate '" + in + "' -o '" + (tmp / "line.ply") + "'", tmp);
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("collinear"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace tinopt
