// End to end: the tinopt executable on the bundled testdata and on bad input.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "test_util.h"
#include "io/text_reader.h"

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

// A Delaunay TIN of the road testdata, written by the CLI into tmp.
std::string road_tin(const test::TempDir& tmp) {
  const std::string tin = tmp / "road.ply";
  const auto r = test::run_tinopt("triangulate -q '" + kRoad + "' -o '" + tin + "'", tmp);
  EXPECT_EQ(r.status, 0) << r.err;
  return tin;
}

TEST(Cli, OptimizeWritesAValidTinAndTheReport) {
  test::TempDir tmp;
  const std::string in = road_tin(tmp), out = tmp / "opt.ply", rep = tmp / "rep.json";
  auto r = test::run_tinopt("optimize '" + in + "' -o '" + out + "' --report '" + rep + "'", tmp);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("anneal"), std::string::npos) << r.err;  // the one-line summary
  const auto j = nlohmann::json::parse(test::read_file(rep));
  for (const char* key : {"faces", "strategy", "energy", "gamma", "max_dihedral_deg", "seed", "levels", "attempts",
                          "swaps", "rejected", "seconds", "energies"})
    EXPECT_TRUE(j.contains(key)) << key;
  for (const char* key : {"valence", "existing_edge", "dihedral", "upward"}) EXPECT_TRUE(j["rejected"].contains(key));
  EXPECT_EQ(j["strategy"], "anneal");
  EXPECT_EQ(j["gamma"].get<double>(), 4.0);
  EXPECT_DOUBLE_EQ(j["max_dihedral_deg"].get<double>(), 120.0);
  EXPECT_LT(j["energies"]["after"]["Fc"].get<double>(), j["energies"]["before"]["Fc"].get<double>());
  EXPECT_GT(j["levels"].get<int>(), 0);

  r = test::run_tinopt("stats --json --gamma 4 '" + out + "'", tmp);
  ASSERT_EQ(r.status, 0) << r.err;
  const auto s = nlohmann::json::parse(r.out);
  EXPECT_TRUE(s["validation"]["ok"].get<bool>());
  EXPECT_EQ(s["faces"], j["faces"]);
  // stats recomputes the energy of the written TIN: it must match what the optimiser reported.
  EXPECT_NEAR(s["energies"]["Fc"].get<double>(), j["energies"]["after"]["Fc"].get<double>(),
              1e-9 * j["energies"]["after"]["Fc"].get<double>());
  std::size_t binned = 0;
  for (const auto& b : s["dihedral_histogram"]["bins"]) binned += b["count"].get<std::size_t>();
  EXPECT_EQ(binned, s["interior_edges"].get<std::size_t>());
}

TEST(Cli, OptimizeIsReproducibleBySeed) {
  test::TempDir tmp;
  const std::string in = road_tin(tmp);
  for (const char* name : {"a.ply", "b.ply"})
    ASSERT_EQ(test::run_tinopt("optimize -q --seed 7 '" + in + "' -o '" + (tmp / name) + "'", tmp).status, 0);
  ASSERT_EQ(test::run_tinopt("optimize -q --seed 8 '" + in + "' -o '" + (tmp / "c.ply") + "'", tmp).status, 0);
  EXPECT_EQ(test::read_file(tmp / "a.ply"), test::read_file(tmp / "b.ply"));
  EXPECT_NE(test::read_file(tmp / "a.ply"), test::read_file(tmp / "c.ply"));
}

TEST(Cli, OptimizeRejectsBadOptionsAndNonTerrainInput) {
  test::TempDir tmp;
  const std::string in = road_tin(tmp), out = tmp / "o.ply";
  auto r = test::run_tinopt("optimize '" + in + "' -o '" + out + "' --gamma 0.5", tmp);
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("gamma"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(out));
  // A closed tetrahedron is no terrain: some faces point down.
  const std::string tet = tmp / "tet.off";
  test::write_file(tet, "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 1 2 3\n3 0 3 2\n");
  r = test::run_tinopt("optimize '" + tet + "' -o '" + out + "'", tmp);
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("--general"), std::string::npos) << r.err;
  r = test::run_tinopt("optimize '" + tet + "' -o '" + out + "' --general -q", tmp);
  EXPECT_EQ(r.status, 0) << r.err;  // nothing to improve on a tetrahedron, but it is accepted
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
