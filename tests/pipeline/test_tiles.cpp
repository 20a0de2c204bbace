// Tiled runs (issue 15): plan, tiles run, merge against the single-process `run` of the same points.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <thread>

#include <nlohmann/json.hpp>

#include "contour/contour_pieces.h"
#include "core/energy.h"
#include "core/memory_available.h"
#include "core/tin_sample.h"
#include "core/tin_stats.h"
#include "core/validate.h"
#include "crs/metric_frame.h"
#include "io/tin_io.h"
#include "pipeline/run_pipeline.h"
#include "pipeline/stages.h"
#include "pipeline/tile_files.h"
#include "pipeline/tile_share.h"
#include "pipeline/tiles.h"
#include "triangulate/delaunay.h"
#include "terrains.h"
#include "test_util.h"
#include "tiled_run.h"
#include "truth_rmse.h"

namespace tinopt {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using test::TempDir;
using test::Tiled;
using test::tiled_run;
using test::triangle_set;

void write_xyz(const std::string& path, const std::vector<Vec3>& points) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  for (const Vec3& p : points) std::fprintf(f, "%.17g %.17g %.17g\n", p.x, p.y, p.z);
  std::fclose(f);
}

json read_json(const std::string& path) { return json::parse(test::read_file(path)); }

MetricFrame utm_zone_32n() {
  MetricFrame f;
  f.kind = MetricFrame::Kind::Utm;
  f.zone = 32;
  f.northp = true;
  f.lon0 = 9;  // the zone's central meridian
  return f;
}

// A GeoJSON file of line strings, each with its z or without (has_z false: 2D, draped).
void write_lines(const std::string& path, const std::vector<ConstraintLine>& lines) {
  std::string features;
  char buf[128];
  for (const ConstraintLine& l : lines) {
    std::string coords;
    for (const Vec3& q : l.points) {
      if (l.has_z) std::snprintf(buf, sizeof buf, "%s[%.17g, %.17g, %.17g]", coords.empty() ? "" : ", ", q.x, q.y, q.z);
      else std::snprintf(buf, sizeof buf, "%s[%.17g, %.17g]", coords.empty() ? "" : ", ", q.x, q.y);
      coords += buf;
    }
    features += std::string(features.empty() ? "" : ",") +
                R"({"type": "Feature", "properties": {}, "geometry": {"type": "LineString", "coordinates": [)" + coords + "]}}";
  }
  test::write_file(path, R"({"type": "FeatureCollection", "features": [)" + features + "]}");
}

RunOptions base_options(const std::string& input, Strategy strategy) {
  RunOptions o;
  o.inputs = {input};
  o.optimize.strategy = strategy;
  o.html = false;
  o.levels.interval = 0.5;
  o.contour_format = "geojson";  // read back below without OGR
  return o;
}

RunResult single_run(RunOptions o, const std::string& outdir) {
  o.outdir = outdir;
  return run_pipeline(o);
}

double rel(double a, double b) { return std::abs(a - b) / std::max(std::abs(b), 1e-300); }

// The end points of the open lines of a contour GeoJSON that do not lie on the TIN's boundary: loose ends
// inside the outline, where a seam broke a curve.
std::size_t ends_inside(const Tin& tin, const std::string& geojson) {
  std::vector<std::array<Vec3, 2>> boundary;
  for (std::size_t t = 0; t < tin.triangles.size(); ++t)
    for (int i = 0; i < 3; ++i)
      if (tin.neighbours[t][i] == kNone)
        boundary.push_back({tin.vertices[tin.triangles[t][(i + 1) % 3]], tin.vertices[tin.triangles[t][(i + 2) % 3]]});
  auto on_boundary = [&](double x, double y) {
    for (const auto& [a, b] : boundary) {
      const double len2 = (b.x - a.x) * (b.x - a.x) + (b.y - a.y) * (b.y - a.y);
      const double cross = (b.x - a.x) * (y - a.y) - (b.y - a.y) * (x - a.x);
      const double along = ((x - a.x) * (b.x - a.x) + (y - a.y) * (b.y - a.y)) / len2;
      if (cross * cross <= 1e-18 * len2 * len2 && along >= -1e-9 && along <= 1 + 1e-9) return true;
    }
    return false;
  };
  std::size_t inside = 0, ends = 0;
  const json doc = read_json(geojson);
  for (const json& f : doc["features"]) {
    const json& c = f["geometry"]["coordinates"];
    const json &first = c.front(), &last = c.back();
    if (first == last) continue;  // a ring
    for (const json* p : {&first, &last}) {
      ++ends;
      inside += !on_boundary((*p)[0].get<double>(), (*p)[1].get<double>());
    }
  }
  EXPECT_GT(ends, 0u);
  return inside;
}

// Lidar-like road: random points, none on the creases, far from the origin; tiles of 80 m over 200 m: 3 x 3.
class RoadTiles : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    tmp_ = new TempDir;
    points_ = terrains::sample_lidar(terrains::extent(road_), 40000, terrains::LidarPattern::Random, 7,
                                     [](double x, double y) { return terrains::road_height(road_, x, y); });
    write_xyz(*tmp_ / "road.xyz", points_);
  }
  static void TearDownTestSuite() {
    delete tmp_;
    single_.clear(), tiled_.clear();
  }
  // The annealed TINs, each computed once for the tests that share them.
  static const Tin& single_optimized(std::uint64_t seed) {
    const std::string k = std::to_string(seed);
    if (!single_.count(k)) {
      RunOptions o = base_options(*tmp_ / "road.xyz", Strategy::Anneal);
      o.optimize.seed = seed;
      single_run(o, *tmp_ / ("single-" + k));
      single_[k] = read_tin(*tmp_ / ("single-" + k + "/optimized.ply"));
    }
    return single_[k];
  }
  static const Tin& tiled_optimized(std::uint64_t seed, double tile) {
    const std::string k = std::to_string(static_cast<int>(tile)) + "-" + std::to_string(seed);
    if (!tiled_.count(k)) {
      RunOptions o = base_options(*tmp_ / "road.xyz", Strategy::Anneal);
      o.optimize.seed = seed;
      tiled_run(o, *tmp_ / ("job-" + k), *tmp_ / ("tiled-" + k), tile);
      tiled_[k] = read_tin(*tmp_ / ("tiled-" + k + "/optimized.ply"));
    }
    return tiled_[k];
  }
  static inline std::map<std::string, Tin> single_, tiled_;
  static inline TempDir* tmp_ = nullptr;
  static inline std::vector<Vec3> points_;
  static inline const terrains::RoadParams road_{};
};

TEST_F(RoadTiles, DelaunayOfThreeByThreeTilesIsTheSingleProcessTinTriangleForTriangle) {
  const RunOptions o = base_options(*tmp_ / "road.xyz", Strategy::None);
  const Tiled t = tiled_run(o, *tmp_ / "job-none", *tmp_ / "out-none", 80);
  ASSERT_EQ(t.job.tiles.size(), 9u);
  single_run(o, *tmp_ / "single-none");
  const Tin merged = read_tin(*tmp_ / "out-none/delaunay.ply");
  const Tin single = read_tin(*tmp_ / "single-none/delaunay.ply");
  EXPECT_EQ(merged.vertices.size(), single.vertices.size());
  EXPECT_EQ(merged.triangles.size(), single.triangles.size());
  EXPECT_TRUE(triangle_set(merged) == triangle_set(single));
  const json a = read_json(*tmp_ / "out-none/report.json"), b = read_json(*tmp_ / "single-none/report.json");
  for (const char* w : {"delaunay", "optimized"}) {
    EXPECT_EQ(a["contours"][w]["features"], b["contours"][w]["features"]) << w;
    EXPECT_EQ(a["contours"][w]["closed"], b["contours"][w]["closed"]) << w;
    EXPECT_LT(rel(a["contours"][w]["total_length"], b["contours"][w]["total_length"]), 1e-12) << w;
  }
  // Every seam crossing was joined: what is left loose is where the single run's open lines end too.
  std::size_t open = b["contours"]["delaunay"]["features"].get<std::size_t>() -
                     b["contours"]["delaunay"]["closed"].get<std::size_t>();
  EXPECT_EQ(a["tiles"]["contour_joins"]["delaunay"]["loose_ends"].get<std::size_t>(), 2 * open);
  EXPECT_GT(a["tiles"]["contour_joins"]["delaunay"]["joins"].get<std::size_t>(), 20u);
  EXPECT_EQ(ends_inside(merged, *tmp_ / "out-none/contours-delaunay.geojson"), 0u);
}

TEST_F(RoadTiles, OptimisedMergeIsValidAndWithinTheTolerancesOfTheSingleRun) {
  // Annealing is random: near-crease RMSE moves by about 4 % from seed to seed (docs/scale.md), so it is
  // compared as the mean of two seeds; F and the contours seed by seed.
  double near_merged = 0, near_single = 0;
  for (std::uint64_t seed : {1, 2}) {
    const std::string k = std::to_string(seed);
    const Tin& merged = tiled_optimized(seed, 80);
    const Tin& single = single_optimized(seed);
    const Tin delaunay = read_tin(*tmp_ / ("single-" + k + "/delaunay.ply"));
    const Validation v = validate(merged, {.terrain = true, .require_single_boundary = true});
    EXPECT_TRUE(v.ok) << (v.problems.empty() ? "" : v.problems.front());
    EXPECT_EQ(v.unused_vertices, 0u);
    EXPECT_EQ(merged.vertices.size(), single.vertices.size());
    EXPECT_LT(rel(compute_stats(merged).xy_area, compute_stats(single).xy_area), 1e-12);
    // The tiles really optimised: well below Delaunay, and within 1 % of the single run.
    const double f_merged = total_energy(merged, {}), f_single = total_energy(single, {});
    EXPECT_LT(f_merged, 0.8 * total_energy(delaunay, {}));
    EXPECT_LT(rel(f_merged, f_single), 0.01) << f_merged << " vs " << f_single;
    const Rmse rm = road_rmse(merged, road_, false), rd = road_rmse(delaunay, road_, false);
    EXPECT_LT(rm.near, 0.5 * rd.near);
    near_merged += rm.near / 2, near_single += road_rmse(single, road_, false).near / 2;
    const json a = read_json(*tmp_ / ("tiled-80-" + k + "/report.json")), b = read_json(*tmp_ / ("single-" + k + "/report.json"));
    EXPECT_LE(std::abs(a["contours"]["optimized"]["features"].get<double>() - b["contours"]["optimized"]["features"].get<double>()),
              std::max(1.0, 0.01 * b["contours"]["optimized"]["features"].get<double>()));
    EXPECT_LT(rel(a["contours"]["optimized"]["total_length"], b["contours"]["optimized"]["total_length"]), 0.01);
    EXPECT_TRUE(a["tins"]["optimized"]["validation"]["ok"].get<bool>());
    // The report's F, taken from Table 1, is the functional of the TINs written, to the bit.
    EXPECT_EQ(a["optimize"]["F_after"].get<double>(), f_merged);
    EXPECT_EQ(a["optimize"]["F_before"].get<double>(), total_energy(read_tin(*tmp_ / ("tiled-80-" + k + "/delaunay.ply")), {}));
    EXPECT_GT(a["tiles"]["seam_pass"]["swaps"].get<std::size_t>(), 0u);
    EXPECT_EQ(ends_inside(merged, *tmp_ / ("tiled-80-" + k + "/contours-optimized.geojson")), 0u);
  }
  EXPECT_LT(rel(near_merged, near_single), 0.05) << near_merged << " vs " << near_single;
}

TEST_F(RoadTiles, ResultDependsNeitherOnTheOrderNorOnParallelJobsAndRerunsGiveTheSameBytes) {
  const RunOptions o = base_options(*tmp_ / "road.xyz", Strategy::Anneal);
  tiled_optimized(1, 80);  // job-80-1 -> tiled-80-1
  // The same job with its tiles in reverse order, two at a time.
  TilePlanOptions p;
  p.run = o;
  p.job_dir = *tmp_ / "job-b";
  p.tile_size = 80;
  const TileJob job = plan_tiles(p);
  std::vector<std::thread> threads;
  for (int start : {0, 1})
    threads.emplace_back([&, start] {
      for (int id = static_cast<int>(job.tiles.size()) - 1 - start; id >= 0; id -= 2) run_tile(job, id, o);
    });
  for (std::thread& th : threads) th.join();
  const std::string share = test::read_file(*tmp_ / "job-b/results/4/tin.bin");
  const std::string pieces = test::read_file(*tmp_ / "job-b/results/4/optimized.pieces");
  run_tile(job, 4, o);
  EXPECT_EQ(test::read_file(*tmp_ / "job-b/results/4/tin.bin"), share);
  EXPECT_EQ(test::read_file(*tmp_ / "job-b/results/4/optimized.pieces"), pieces);
  RunOptions m = o;
  m.outdir = *tmp_ / "out-b";
  merge_tiles(read_tile_job(*tmp_ / "job-b"), m);
  for (const char* f : {"delaunay.ply", "optimized.ply", "contours-delaunay.geojson", "contours-optimized.geojson"})
    EXPECT_EQ(test::read_file(*tmp_ / ("tiled-80-1/" + std::string(f))), test::read_file(*tmp_ / ("out-b/" + std::string(f)))) << f;
}

TEST_F(RoadTiles, OtherTileSizesStayWithinTheTolerances) {
  // 120 m tiles: 3 x 2 of them, their seams elsewhere than the 80 m ones'.
  double near_merged = 0, near_single = 0;
  for (std::uint64_t seed : {1, 2}) {
    const Tin& merged = tiled_optimized(seed, 120);
    const Tin& single = single_optimized(seed);
    EXPECT_TRUE(validate(merged, {.terrain = true, .require_single_boundary = true}).ok);
    EXPECT_LT(rel(total_energy(merged, {}), total_energy(single, {})), 0.01);
    near_merged += road_rmse(merged, road_, false).near / 2, near_single += road_rmse(single, road_, false).near / 2;
  }
  EXPECT_EQ(read_json(*tmp_ / "tiled-120-1/report.json")["tiles"]["count"], 6);
  EXPECT_LT(rel(near_merged, near_single), 0.05) << near_merged << " vs " << near_single;
}

// A 1 m grid: four cocircular points in every cell, so the Delaunay TIN is not unique. CGAL's symbolic
// perturbation splits each cell the same way whichever points a tile holds. The last column of points
// (x = 120) is a tile of its own.
TEST(TilesOnAGrid, DelaunayMergeEqualsTheSingleProcessTin) {
  TempDir tmp;
  const terrains::RoadParams road{};
  std::vector<Vec3> points;
  for (int j = 0; j <= 120; ++j)
    for (int i = 0; i <= 120; ++i) {
      const double x = road.origin_x + i, y = road.origin_y + j;
      points.push_back({x, y, terrains::road_height(road, x, y)});
    }
  write_xyz(tmp / "grid.xyz", points);
  const RunOptions o = base_options(tmp / "grid.xyz", Strategy::None);
  const Tiled t = tiled_run(o, tmp / "job", tmp / "out", 40);
  EXPECT_EQ(t.job.tiles.size(), 16u);
  single_run(o, tmp / "single");
  const Tin merged = read_tin(tmp / "out/delaunay.ply"), single = read_tin(tmp / "single/delaunay.ply");
  EXPECT_EQ(merged.triangles.size(), 2u * 120 * 120);
  EXPECT_TRUE(triangle_set(merged) == triangle_set(single));
  const json a = read_json(tmp / "out/report.json"), b = read_json(tmp / "single/report.json");
  EXPECT_EQ(a["contours"]["delaunay"]["features"], b["contours"]["delaunay"]["features"]);
  EXPECT_LT(rel(a["contours"]["delaunay"]["total_length"], b["contours"]["delaunay"]["total_length"]), 1e-12);
}

// A lake wider than the halo: the triangles across it reach beyond the first halo, so the tiles around it
// grow theirs until those triangles are final. The job in tmp/job, of tmp/lake.xyz.
TileJob plan_lake_job(const TempDir& tmp, const RunOptions& o) {
  const terrains::RoadParams road{};
  std::vector<Vec3> points = terrains::sample_lidar(terrains::extent(road), 8000, terrains::LidarPattern::Jittered, 3,
                                                    [&](double x, double y) { return terrains::road_height(road, x, y); });
  // The lake: a disc of 35 m around a tile corner (500080, 5400080).
  std::erase_if(points, [&](const Vec3& p) { return std::hypot(p.x - 500080, p.y - 5400080) < 35; });
  write_xyz(tmp / "lake.xyz", points);
  TilePlanOptions p;
  p.run = o;
  p.job_dir = tmp / "job";
  p.tile_size = 80;
  p.halo = 5;
  return plan_tiles(p);
}

TEST(TilesWithAVoid, HaloGrowsUntilEveryKeptTriangleIsFinal) {
  TempDir tmp;
  RunOptions o = base_options(tmp / "lake.xyz", Strategy::None);
  const TileJob job = plan_lake_job(tmp, o);
  std::size_t grown = 0;
  for (const TileInfo& t : job.tiles) {
    const json s = run_tile(job, t.id, o);
    grown += s["halo_grown"].get<bool>();
    EXPECT_EQ(s["halo_grown"].get<bool>(), s["cells_added"].get<std::size_t>() > 0);
  }
  EXPECT_GE(grown, 1u);
  o.outdir = tmp / "out";
  const RunResult r = merge_tiles(read_tile_job(tmp / "job"), o);
  EXPECT_FALSE(r.report["tiles"]["halo_grown"].empty());
  single_run(o, tmp / "single");
  EXPECT_TRUE(triangle_set(read_tin(tmp / "out/delaunay.ply")) == triangle_set(read_tin(tmp / "single/delaunay.ply")));
}

// A point alone in its tile, far from the rest: its tile has too few points to triangulate until it has
// loaded a wide neighbourhood, and the triangles to it span several tiles.
TEST(TilesWithAVoid, APointFarFromTheRestStillJoinsTheTin) {
  TempDir tmp;
  std::vector<Vec3> points = test::random_points(3000, 4, 100.0);
  points.push_back({330, 55, 7});
  write_xyz(tmp / "p.xyz", points);
  RunOptions o = base_options(tmp / "p.xyz", Strategy::None);
  o.triangulate.sliver_ratio = 0;  // the convex hull, slivers and all
  const Tiled t = tiled_run(o, tmp / "job", tmp / "out", 40);
  single_run(o, tmp / "single");
  EXPECT_TRUE(triangle_set(read_tin(tmp / "out/delaunay.ply")) == triangle_set(read_tin(tmp / "single/delaunay.ply")));
  EXPECT_EQ(read_tin(tmp / "out/delaunay.ply").vertices.size(), points.size());
}

// Points repeated at the same XY with other heights: each tile merges them as `run` does (--duplicates
// mean, in input order), so the merged vertices have the single run's heights, bit for bit.
TEST(TilesWithDuplicates, MergedHeightsAreTheSingleRunsBitForBit) {
  TempDir tmp;
  std::vector<Vec3> points = test::random_points(4000, 9, 100.0);
  for (std::size_t k = 0; k < 4000; k += 7) points.push_back({points[k].x, points[k].y, points[k].z + 0.1 * (k % 5)});
  for (std::size_t k = 0; k < 4000; k += 13) points.push_back({points[k].x, points[k].y, points[k].z - 0.3});
  write_xyz(tmp / "dup.xyz", points);
  RunOptions o = base_options(tmp / "dup.xyz", Strategy::None);
  const Tiled t = tiled_run(o, tmp / "job", tmp / "out", 30);
  single_run(o, tmp / "single");
  const Tin merged = read_tin(tmp / "out/delaunay.ply"), single = read_tin(tmp / "single/delaunay.ply");
  EXPECT_TRUE(triangle_set(merged) == triangle_set(single));
  std::set<std::array<double, 3>> a, b;
  for (const Vec3& p : merged.vertices) a.insert({p.x, p.y, p.z});
  for (const Vec3& p : single.vertices) b.insert({p.x, p.y, p.z});
  EXPECT_EQ(a.size(), 4000u);
  EXPECT_TRUE(a == b);
  EXPECT_EQ(t.merged.report["input"]["duplicates_merged"], read_json(tmp / "single/report.json")["input"]["duplicates_merged"]);
}

TEST(TilesPlan, EveryPointIsInExactlyOneTileFileInsideItsBounds) {
  TempDir tmp;
  const std::vector<Vec3> points = test::random_points(5000, 11, 300.0);
  write_xyz(tmp / "p.xyz", points);
  TilePlanOptions p;
  p.run = base_options(tmp / "p.xyz", Strategy::None);
  p.job_dir = tmp / "job";
  p.tile_size = 64;
  const TileJob job = plan_tiles(p);
  EXPECT_EQ(job.points, points.size());
  std::multiset<std::array<double, 3>> seen;
  for (const TileInfo& t : job.tiles) {
    const std::string path = tmp / ("job/tiles/" + std::to_string(t.id) + ".bin");
    const TilePointsHeader h = read_tile_header(path);
    std::vector<Vec3> pts;
    std::vector<std::uint64_t> ids;
    read_tile_cells(path, h, 0, 0, h.cells, h.cells, 0, pts, ids);
    EXPECT_EQ(pts.size(), t.points);
    for (const Vec3& q : pts) {
      EXPECT_TRUE(q.x >= t.col * 64.0 && q.x < (t.col + 1) * 64.0 && q.y >= t.row * 64.0 && q.y < (t.row + 1) * 64.0);
      seen.insert({q.x, q.y, q.z});
    }
  }
  std::multiset<std::array<double, 3>> want;
  for (const Vec3& q : points) want.insert({q.x, q.y, q.z});
  EXPECT_TRUE(seen == want);
  const json m = read_json(tmp / "job/manifest.json");
  EXPECT_EQ(m["tiles"].size(), job.tiles.size());
  EXPECT_EQ(m["format"], "tinopt-tiles");
  EXPECT_GT(m["memory_per_tile_bytes"].get<double>(), 0);
  // The merge holds a whole TIN of the job: its estimate grows with every point, not with the tile.
  EXPECT_EQ(m["memory_merge_bytes"].get<std::size_t>(), points.size() * kMergeBytesPerPoint + kMergeFixedBytes);
  // A copy of the vertices in another output CRS, and lon/lat input's points as read, add to it.
  GeometryFrame lonlat;
  lonlat.geographic = true;
  EXPECT_EQ(merge_memory_estimate(1000, GeometryFrame{}, true), 1000 * (kMergeBytesPerPoint + kMergeVertexCopyBytes) + kMergeFixedBytes);
  EXPECT_EQ(merge_memory_estimate(1000, lonlat, false), 1000 * (kMergeBytesPerPoint + 2 * kMergeVertexCopyBytes) + kMergeFixedBytes);
  // A second plan into the same folder needs --overwrite.
  EXPECT_NE(test::error_of([&] { plan_tiles(p); }).find("--overwrite"), std::string::npos);
  p.overwrite = true;
  EXPECT_EQ(plan_tiles(p).tiles.size(), job.tiles.size());
}

TEST(TilesPlan, DefaultTileSizeKeepsOneTileUnderTheMemoryBudget) {
  TempDir tmp;
  write_xyz(tmp / "p.xyz", test::random_points(20000, 5, 1000.0));
  TilePlanOptions p;
  p.run = base_options(tmp / "p.xyz", Strategy::None);
  p.job_dir = tmp / "job";
  p.memory_budget = 2000 * kTileBytesPerPoint;  // 2000 points a tile
  const TileJob job = plan_tiles(p);
  EXPECT_GT(job.tiles.size(), 8u);
  const json m = read_json(tmp / "job/manifest.json");
  EXPECT_LE(m["memory_per_tile_bytes"].get<double>(), 2.0 * static_cast<double>(p.memory_budget) + kTileFixedBytes);
}

// --max-edge across seams: two lakes, one across a tile corner, one across a seam, and a bay cut into the
// outline, in sparse random points; the long triangles form clusters that reach over the seams, which each
// tile must hold whole (and final) to peel them as the single run does.
TEST(TilesWithMaxEdge, MergedTinIsTheSingleRunsTrimmedTin) {
  TempDir tmp;
  const terrains::RoadParams road{};
  std::vector<Vec3> points = terrains::sample_lidar(terrains::extent(road), 6000, terrains::LidarPattern::Random, 5,
                                                    [&](double x, double y) { return terrains::road_height(road, x, y); });
  std::erase_if(points, [&](const Vec3& p) {
    const double u = p.x - road.origin_x, v = p.y - road.origin_y;
    return std::hypot(u - 80, v - 80) < 25 || std::hypot(u - 160, v - 120) < 18 || (u > 110 && u < 140 && v < 60);
  });
  write_xyz(tmp / "lakes.xyz", points);
  RunOptions o = base_options(tmp / "lakes.xyz", Strategy::None);
  o.triangulate.max_edge = 6;
  const Tiled t = tiled_run(o, tmp / "job", tmp / "out", 80);
  ASSERT_EQ(t.job.tiles.size(), 9u);
  const RunResult single = single_run(o, tmp / "single");
  const Tin merged = read_tin(tmp / "out/delaunay.ply"), one = read_tin(tmp / "single/delaunay.ply");
  EXPECT_EQ(merged.triangles.size(), one.triangles.size());
  EXPECT_TRUE(triangle_set(merged) == triangle_set(one));
  const json& a = t.merged.report["constraints"];
  const json& b = single.report["constraints"];
  EXPECT_EQ(a["max_edge_removed"], b["max_edge_removed"]);
  EXPECT_EQ(a["max_edge_kept"], b["max_edge_kept"]);
  EXPECT_GT(b["max_edge_removed"].get<int>(), 100);
  const json& v = single.report["tins"]["delaunay"]["validation"];
  EXPECT_GE(v["boundary_loops"].get<int>(), 3) << v;  // the outline and both lakes
  EXPECT_EQ(t.merged.report["tins"]["delaunay"]["validation"], v);
  EXPECT_EQ(ends_inside(merged, tmp / "out/contours-delaunay.geojson"), 0u);
  // Optimised (greedy), the tiles work on the trimmed TIN as `run` does: valid, with the same outline.
  RunOptions an = o;
  an.optimize.strategy = Strategy::Greedy;
  tiled_run(an, tmp / "job-greedy", tmp / "out-greedy", 80);
  const Tin g = read_tin(tmp / "out-greedy/optimized.ply");
  const Validation gv = validate(g, {.terrain = true});
  EXPECT_TRUE(gv.ok) << (gv.problems.empty() ? "" : gv.problems.front());
  EXPECT_EQ(gv.boundary_loops, static_cast<std::size_t>(v["boundary_loops"].get<int>()));
  EXPECT_LT(rel(compute_stats(g).xy_area, compute_stats(one).xy_area), 1e-12);
}

// Breaklines and a boundary with a hole, across the seams of 3 x 3 tiles: the road without points on its
// creases, the four creases as 3D breaklines, a 2D line (draped) across them, a dyke the optimiser would
// flatten, clipped to a concave ring with a hole. Every tile inserts every line, so the merge is the single
// run's constrained TIN.
class ConstrainedTiles : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    tmp_ = new TempDir;
    std::vector<Vec3> points = terrains::sample_lidar(terrains::extent(road_), 30000, terrains::LidarPattern::Random, 9,
                                                      [](double x, double y) { return terrains::road_height(road_, x, y); });
    write_xyz(*tmp_ / "road.xyz", points);
    std::vector<ConstraintLine> lines;
    for (const terrains::RoadCreaseLine& l : terrains::road_crease_lines(road_, 3.0))
      creases_.push_back(l.points), lines.push_back({l.points, true, ""});
    const double x0 = road_.origin_x, y0 = road_.origin_y;
    lines.push_back({{{x0 + 15, y0 + 20, 0}, {x0 + 95, y0 + 105, 0}, {x0 + 185, y0 + 170, 0}}, false, ""});
    // A dyke: a 3D line 1.5 m above the ground, across four tiles; the optimiser would flatten it.
    std::vector<Vec3> dyke;
    for (int k = 0; k <= 160; ++k) {
      const double x = x0 + 20 + k, y = y0 + 150 - 0.6875 * k;
      dyke.push_back({x, y, terrains::road_height(road_, x, y) + 1.5});
    }
    lines.push_back({dyke, true, ""});
    write_lines(*tmp_ / "lines.geojson", lines);
    char line[128];
    auto pt = [&](double u, double v) {
      std::snprintf(line, sizeof line, "[%.17g, %.17g]", x0 + u, y0 + v);
      return std::string(line);
    };
    // An L (concave at (120, 110)) with a hole that a seam (x0 + 80 lies on no grid line, but 160 does) crosses.
    test::write_file(*tmp_ / "area.geojson",
                     R"({"type": "FeatureCollection", "features": [{"type": "Feature", "properties": {}, "geometry":
                     {"type": "Polygon", "coordinates": [[)" + pt(8, 8) + "," + pt(192, 8) + "," + pt(192, 110) + "," +
                         pt(120, 110) + "," + pt(120, 192) + "," + pt(8, 192) + "],[" + pt(140, 30) + "," + pt(175, 30) +
                         "," + pt(175, 70) + "," + pt(140, 70) + "]]}}]}");
  }
  static void TearDownTestSuite() { delete tmp_; }
  static RunOptions options(Strategy s) {
    RunOptions o = base_options(*tmp_ / "road.xyz", s);
    o.constraints.breaklines = {*tmp_ / "lines.geojson"};
    o.constraints.boundary = {*tmp_ / "area.geojson"};
    return o;
  }
  // How many of the segments (by their ends' XY) are edges of the TIN.
  static std::size_t edges_among(const Tin& tin, const std::vector<std::array<Vec3, 2>>& segments) {
    std::map<std::pair<double, double>, Index> at;
    for (std::size_t v = 0; v < tin.vertices.size(); ++v) at[{tin.vertices[v].x, tin.vertices[v].y}] = static_cast<Index>(v);
    std::set<std::pair<Index, Index>> edges;
    for (const Triangle& t : tin.triangles)
      for (int i = 0; i < 3; ++i) edges.insert({std::min(t[i], t[(i + 1) % 3]), std::max(t[i], t[(i + 1) % 3])});
    std::size_t n = 0;
    for (const auto& [p, q] : segments) {
      const auto a = at.find({p.x, p.y}), b = at.find({q.x, q.y});
      if (a != at.end() && b != at.end()) n += edges.count({std::min(a->second, b->second), std::max(a->second, b->second)});
    }
    return n;
  }
  // How many of the creases' segments are edges of the TIN (a crossing splits one).
  static std::size_t crease_edges(const Tin& tin) {
    std::vector<std::array<Vec3, 2>> segments;
    for (const std::vector<Vec3>& l : creases_)
      for (std::size_t i = 0; i + 1 < l.size(); ++i) segments.push_back({l[i], l[i + 1]});
    return edges_among(tin, segments);
  }
  // How many of the single run's constrained edges (creases, the other lines, the rings, cut where they
  // cross) are edges of the TIN, and how many there are.
  static std::pair<std::size_t, std::size_t> constrained_kept(const Tin& tin) {
    const RunOptions o = options(Strategy::None);
    const PointsTin p = points_to_tin(o.inputs, o.read, o.triangulate, {}, {}, o.constraints);
    std::vector<std::array<Vec3, 2>> segments;
    for (const auto& e : p.triangulation.constrained_edges)
      segments.push_back({p.triangulation.tin.vertices[e[0]], p.triangulation.tin.vertices[e[1]]});
    return {edges_among(tin, segments), segments.size()};
  }
  static std::size_t crease_segments() {
    std::size_t n = 0;
    for (const auto& l : creases_) n += l.size() - 1;
    return n;
  }
  static inline TempDir* tmp_ = nullptr;
  static inline const terrains::RoadParams road_{};
  static inline std::vector<std::vector<Vec3>> creases_;
};

TEST_F(ConstrainedTiles, DelaunayMergeIsTheSingleRunsConstrainedTinWithItsHeightsAndCounts) {
  const RunOptions o = options(Strategy::None);
  const Tiled t = tiled_run(o, *tmp_ / "job-none", *tmp_ / "out-none", 80);
  ASSERT_EQ(t.job.tiles.size(), 9u);
  single_run(o, *tmp_ / "single-none");
  const Tin merged = read_tin(*tmp_ / "out-none/delaunay.ply"), single = read_tin(*tmp_ / "single-none/delaunay.ply");
  // A ring edge 184 m long hides the points beyond it: the triangles beside it are final without them, so
  // no tile loads the whole job.
  for (const json& st : t.merged.report["tiles"]["status"])
    EXPECT_LT(st["points_loaded"].get<std::size_t>(), t.job.points / 2) << st["tile"];
  EXPECT_EQ(merged.triangles.size(), single.triangles.size());
  EXPECT_TRUE(triangle_set(merged) == triangle_set(single));
  // The same vertices with the same heights, the draped line's and the crossings' too.
  auto sorted = [](std::vector<Vec3> v) {
    std::sort(v.begin(), v.end(), [](const Vec3& a, const Vec3& b) { return std::tie(a.x, a.y, a.z) < std::tie(b.x, b.y, b.z); });
    return v;
  };
  EXPECT_TRUE(sorted(merged.vertices) == sorted(single.vertices));
  const json a = read_json(*tmp_ / "out-none/report.json"), b = read_json(*tmp_ / "single-none/report.json");
  for (const char* k : {"breaklines", "lines_2d_draped", "constrained_edges", "vertices_inserted", "vertices_draped",
                        "vertices_on_points", "crossings", "points_outside_boundary"})
    EXPECT_EQ(a["constraints"][k], b["constraints"][k]) << k;
  EXPECT_GT(b["constraints"]["crossings"].get<int>(), 4);  // the 2D line and the rings across the creases
  EXPECT_GT(b["constraints"]["points_outside_boundary"].get<int>(), 1000);
  EXPECT_EQ(a["input"]["duplicates_merged"], b["input"]["duplicates_merged"]);
  EXPECT_EQ(a["tins"]["delaunay"]["validation"], b["tins"]["delaunay"]["validation"]);
  EXPECT_EQ(b["tins"]["delaunay"]["validation"]["boundary_loops"].get<int>(), 2);  // the L and the hole
  EXPECT_EQ(crease_edges(merged), crease_edges(single));
  EXPECT_GT(crease_edges(merged), crease_segments() / 2);  // those the boundary keeps
  for (const char* w : {"delaunay", "optimized"}) {
    EXPECT_EQ(a["contours"][w]["features"], b["contours"][w]["features"]) << w;
    EXPECT_LT(rel(a["contours"][w]["total_length"], b["contours"][w]["total_length"]), 1e-12) << w;
  }
  EXPECT_EQ(ends_inside(merged, *tmp_ / "out-none/contours-delaunay.geojson"), 0u);
  // LandXML keeps the breaklines as chains in the merge too.
  RunOptions x = o;
  x.tin_format = "xml";
  tiled_run(x, *tmp_ / "job-xml", *tmp_ / "out-xml", 80);
  single_run(x, *tmp_ / "single-xml");
  const std::string mx = test::read_file(*tmp_ / "out-xml/delaunay.xml"), sx = test::read_file(*tmp_ / "single-xml/delaunay.xml");
  auto count = [](const std::string& text, const std::string& what) {
    std::size_t n = 0;
    for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
    return n;
  };
  EXPECT_EQ(count(mx, "<Breakline"), count(sx, "<Breakline"));
  EXPECT_GE(count(sx, "<Breakline"), 6u);  // the six lines, cut where they leave the boundary
}

TEST_F(ConstrainedTiles, OptimisedMergeKeepsEveryConstrainedEdgeAndIsValid) {
  const RunOptions o = options(Strategy::Anneal);
  tiled_run(o, *tmp_ / "job-anneal", *tmp_ / "out-anneal", 80);
  single_run(o, *tmp_ / "single-anneal");
  const Tin merged = read_tin(*tmp_ / "out-anneal/optimized.ply"), single = read_tin(*tmp_ / "single-anneal/optimized.ply");
  const Validation v = validate(merged, {.terrain = true});
  EXPECT_TRUE(v.ok) << (v.problems.empty() ? "" : v.problems.front());
  EXPECT_EQ(v.boundary_loops, 2u);
  EXPECT_EQ(crease_edges(merged), crease_edges(single));
  EXPECT_EQ(crease_edges(merged), crease_edges(read_tin(*tmp_ / "out-anneal/delaunay.ply")));
  const auto [kept, all] = constrained_kept(merged);
  EXPECT_EQ(kept, all);
  EXPECT_GT(all, 200u);
  const json a = read_json(*tmp_ / "out-anneal/report.json"), b = read_json(*tmp_ / "single-anneal/report.json");
  EXPECT_EQ(a["constraints"]["constrained_edges"], b["constraints"]["constrained_edges"]);
  EXPECT_LT(rel(compute_stats(merged).xy_area, compute_stats(single).xy_area), 1e-12);
  const double f_merged = total_energy(merged, {}), f_single = total_energy(single, {});
  EXPECT_LT(rel(f_merged, f_single), 0.01) << f_merged << " vs " << f_single;
  EXPECT_LT(f_merged, total_energy(read_tin(*tmp_ / "out-anneal/delaunay.ply"), {}));
  EXPECT_GT(a["optimize"]["swaps"].get<int>(), 100);
}

// Kerbs and edges of pavement: many short lines all over the job, some crossing. A tile reads and inserts
// only the pieces near it (the rings whole), yet the merge is the single run's TIN with its counts.
TEST(TilesWithConstraints, EachTileInsertsOnlyTheLinesNearItAndTheMergeIsTheSingleRun) {
  TempDir tmp;
  const terrains::RoadParams road{};
  const terrains::Extent box = terrains::extent(road);
  auto ground = [&](double x, double y) { return terrains::road_height(road, x, y); };
  write_xyz(tmp / "p.xyz", terrains::sample_lidar(box, 20000, terrains::LidarPattern::Random, 5, ground));
  test::Rng rng(11);
  std::vector<ConstraintLine> kerbs;
  for (int k = 0; k < 90; ++k) {
    ConstraintLine& l = kerbs.emplace_back();
    l.has_z = k % 4 != 0;
    const double x = rng.uniform(box.x0 + 10, box.x1 - 30), y = rng.uniform(box.y0 + 10, box.y1 - 30);
    const double a = rng.uniform(0, 6.283), len = rng.uniform(8, 20);
    for (int i = 0; i < 3; ++i) {
      const double px = x + i * len / 2 * std::cos(a) + (i == 1 ? rng.uniform(-1, 1) : 0), py = y + i * len / 2 * std::sin(a);
      l.points.push_back({px, py, ground(px, py) + 0.2});
    }
  }
  write_lines(tmp / "kerbs.geojson", kerbs);
  RunOptions o = base_options(tmp / "p.xyz", Strategy::None);
  o.constraints.breaklines = {tmp / "kerbs.geojson"};
  const Tiled t = tiled_run(o, tmp / "job", tmp / "out", 80);
  ASSERT_EQ(t.job.tiles.size(), 9u);
  single_run(o, tmp / "single");
  std::size_t fewest = 1 << 30, fewest_read = 1 << 30, all = 0;
  for (const json& st : t.merged.report["tiles"]["status"]) {
    const json& pieces = st["line_pieces"];
    fewest = std::min(fewest, pieces["inserted"].get<std::size_t>());
    fewest_read = std::min(fewest_read, pieces["read"].get<std::size_t>());
    all = pieces["of"].get<std::size_t>();
    EXPECT_LT(pieces["inserted"].get<std::size_t>(), all * 3 / 5) << st["tile"];
    // What the finality checks asked about beyond what it inserted, and no more than that: not the whole file.
    EXPECT_GE(pieces["read"].get<std::size_t>(), pieces["inserted"].get<std::size_t>()) << st["tile"];
    EXPECT_LT(pieces["read"].get<std::size_t>(), all * 3 / 4) << st["tile"];
  }
  EXPECT_GT(all, 180u);
  EXPECT_LT(fewest, all / 3);  // a corner tile
  EXPECT_LT(fewest_read, all / 2);
  const Tin merged = read_tin(tmp / "out/delaunay.ply"), single = read_tin(tmp / "single/delaunay.ply");
  EXPECT_TRUE(triangle_set(merged) == triangle_set(single));
  auto sorted = [](std::vector<Vec3> v) {
    std::sort(v.begin(), v.end(), [](const Vec3& a, const Vec3& b) { return std::tie(a.x, a.y, a.z) < std::tie(b.x, b.y, b.z); });
    return v;
  };
  EXPECT_TRUE(sorted(merged.vertices) == sorted(single.vertices));
  const json a = read_json(tmp / "out/report.json"), b = read_json(tmp / "single/report.json");
  for (const char* k : {"constrained_edges", "vertices_inserted", "vertices_draped", "vertices_on_points", "crossings",
                        "crossing_z_spread"})
    EXPECT_EQ(a["constraints"][k], b["constraints"][k]) << k;
  EXPECT_GT(b["constraints"]["crossings"].get<int>(), 3);
  for (const char* w : {"delaunay", "optimized"})
    EXPECT_EQ(a["contours"][w]["features"], b["contours"][w]["features"]) << w;
}

// A pond where four tiles meet, with lines on it (a jetty, a weir) and no points: the triangles across the pond
// are final by the points, yet a line far from a tile's cells crosses some. The tile must load that line's
// cells and insert it (LineIndex::breaks). Then a lake as large as a tile, whose tile has no points: tile 0
// counts its lines' vertices, and inserts them.
TEST(TilesWithConstraints, LinesInAVoidReachEveryTileWhoseTrianglesTheyCross) {
  const terrains::RoadParams road{};
  const terrains::Extent box = terrains::extent(road);
  auto ground = [&](double x, double y) { return terrains::road_height(road, x, y); };
  struct Void {
    double cx, cy, half;
    std::size_t tiles;
  };
  for (const Void& w : {Void{box.x0 + 80, box.y0 + 80, 40, 9}, Void{box.x0 + 120, box.y0 + 120, 40.5, 8}}) {
    TempDir tmp;
    std::vector<Vec3> points;
    for (const Vec3& p : terrains::sample_lidar(box, 24000, terrains::LidarPattern::Random, 6, ground))
      if (std::max(std::abs(p.x - w.cx), std::abs(p.y - w.cy)) > w.half) points.push_back(p);
    write_xyz(tmp / "p.xyz", points);
    test::Rng rng(3);
    std::vector<ConstraintLine> lines;
    for (int k = 0; k < 24; ++k) {
      const double x = w.cx + rng.uniform(-36, 30), y = w.cy + rng.uniform(-36, 36), a = rng.uniform(0, 3.1416);
      lines.push_back({{{x, y, 101.0 + k % 3}, {x + 6 * std::cos(a), y + 6 * std::sin(a), 101.5}}, true, ""});
    }
    write_lines(tmp / "pond.geojson", lines);
    RunOptions o = base_options(tmp / "p.xyz", Strategy::None);
    o.constraints.breaklines = {tmp / "pond.geojson"};
    const Tiled t = tiled_run(o, tmp / "job", tmp / "out", 80);
    ASSERT_EQ(t.job.tiles.size(), w.tiles);
    single_run(o, tmp / "single");
    const Tin merged = read_tin(tmp / "out/delaunay.ply"), single = read_tin(tmp / "single/delaunay.ply");
    EXPECT_TRUE(triangle_set(merged) == triangle_set(single)) << w.tiles;
    EXPECT_EQ(merged.triangles.size(), single.triangles.size());
    const json a = read_json(tmp / "out/report.json"), b = read_json(tmp / "single/report.json");
    for (const char* k : {"constrained_edges", "vertices_inserted", "vertices_on_points", "crossings"})
      EXPECT_EQ(a["constraints"][k], b["constraints"][k]) << k << ", " << w.tiles << " tiles";
    std::size_t fewest = 1 << 30;
    for (const json& st : t.merged.report["tiles"]["status"]) fewest = std::min(fewest, st["line_pieces"]["inserted"].get<std::size_t>());
    if (w.tiles == 9) {
      EXPECT_LT(fewest, 24u);  // some tile leaves lines out
    }
  }
}

// An outline whose notch leaves the top right tile outside, and 30 ponds cut out of it: a tile inserts only the
// rings that pass near it. The outline passes far from the inner tiles, which learn from the plan that it
// encloses them; the tile outside it gets an empty TIN and owns nothing. Then the same with a tile's square
// without points, in two ways. A lake around it with two islands in it: the islands' triangles have no corner
// in a tile, so tile 0 owns them and inserts every ring (the lake passes far from it). Or a moat around it and
// an island inside, their vertices in the tiles beside it: the island's triangles across the square, which only
// its vertices make, go to a tile holding a corner, which inserts both rings; tile 0 inserts neither, and would
// not make them. Each merge is the single run.
TEST(TilesWithConstraints, EachTileInsertsOnlyTheRingsNearItAndTheMergeIsTheSingleRun) {
  const terrains::RoadParams road{};
  const terrains::Extent box = terrains::extent(road);
  auto ground = [&](double x, double y) { return terrains::road_height(road, x, y); };
  char buf[96];
  auto ring = [&](const std::vector<std::array<double, 2>>& uv) {
    std::string r;
    for (std::size_t k = 0; k <= uv.size(); ++k) {
      std::snprintf(buf, sizeof buf, "%s[%.17g, %.17g]", k ? ", " : "", box.x0 + uv[k % uv.size()][0], box.y0 + uv[k % uv.size()][1]);
      r += buf;
    }
    return "[" + r + "]";
  };
  auto pond = [&](double u, double v, double h) {
    return std::string(",").append(ring({{u - h, v - h}, {u + h, v - h}, {u + h, v + h}, {u, v + 1.6 * h}, {u - h, v + h}}));
  };
  enum Case { kFull, kIslands, kNested };
  for (const Case c : {kFull, kIslands, kNested}) {
    const bool empty_tile = c != kFull;
    TempDir tmp;
    // No points in a 40 m tile (with the moat, in the island, a little wider).
    const double e0 = c == kNested ? 79 : 80, e1 = c == kNested ? 121 : 120;
    auto in_empty = [&](double u, double v) { return u >= e0 && u < e1 && v >= e0 && v < e1; };
    std::vector<Vec3> points;
    for (const Vec3& p : terrains::sample_lidar(box, 20000, terrains::LidarPattern::Random, 4, ground))
      if (!empty_tile || !in_empty(p.x - box.x0, p.y - box.y0)) points.push_back(p);
    write_xyz(tmp / "p.xyz", points);
    // The 40 m tiles' top right one, [160, 200]^2 here, lies 30 m beyond the notch: beyond its halo.
    std::string polygon = ring({{5, 5}, {195, 5}, {195, 130}, {130, 130}, {130, 195}, {5, 195}});
    test::Rng rng(8);
    std::vector<std::array<double, 2>> ponds;
    while (ponds.size() < 30) {
      const double u = rng.uniform(15, 185), v = rng.uniform(15, 185);
      bool clear = !(u > 120 && v > 120) && !(empty_tile && u > 70 && u < 130 && v > 70 && v < 130);
      for (const auto& q : ponds) clear = clear && std::max(std::abs(q[0] - u), std::abs(q[1] - v)) > 12;
      if (!clear) continue;
      ponds.push_back({u, v});
      polygon += pond(u, v, rng.uniform(2, 4));
    }
    auto square = [&](double a, double b) { return std::string(",").append(ring({{a, a}, {b, a}, {b, b}, {a, b}})); };
    if (c == kIslands) polygon += square(75, 125) + pond(92, 95, 3) + pond(108, 104, 3);
    if (c == kNested) polygon += square(74, 126) + square(79, 121);
    test::write_file(tmp / "area.geojson",
                     R"({"type": "FeatureCollection", "features": [{"type": "Feature", "properties": {}, "geometry":
                     {"type": "Polygon", "coordinates": [)" + polygon + "]}}]}");
    RunOptions o = base_options(tmp / "p.xyz", Strategy::None);
    o.constraints.boundary = {tmp / "area.geojson"};
    const Tiled t = tiled_run(o, tmp / "job", tmp / "out", 40);
    ASSERT_EQ(t.job.tiles.size(), empty_tile ? 24u : 25u);
    single_run(o, tmp / "single");
    std::size_t fewest = 1 << 30, most = 0, all = 0, outside = 0;
    for (const json& st : t.merged.report["tiles"]["status"]) {
      const std::size_t inserted = st["line_pieces"]["inserted"].get<std::size_t>();
      all = st["line_pieces"]["of"].get<std::size_t>();
      fewest = std::min(fewest, inserted);
      if (st["tile"] != 0) most = std::max(most, inserted);
      if (st["tile"] == 0) {
        EXPECT_EQ(inserted == all, c == kIslands) << inserted << " of " << all;
      }
      if (st["col"].get<std::int64_t>() * 40 >= box.x0 + 160 && st["row"].get<std::int64_t>() * 40 >= box.y0 + 160) {
        ++outside;
        // Its TIN is empty, unless rings every tile inserts (those with a vertex where no tile is) add theirs.
        if (!empty_tile) {
          EXPECT_EQ(st["tin_triangles"], 0) << st.dump();
        }
        EXPECT_EQ(st["owned_triangles"]["delaunay"], 0) << st["tile"];
        EXPECT_EQ(st["constraints"]["points_outside_boundary"], st["points"]) << st["tile"];
      }
    }
    EXPECT_EQ(outside, 1u);
    EXPECT_GT(all, 150u);
    EXPECT_LT(fewest, all / 5);  // an inner tile: a few ponds, no outline
    EXPECT_LT(most, all * 2 / 3);
    const Tin merged = read_tin(tmp / "out/delaunay.ply"), single = read_tin(tmp / "single/delaunay.ply");
    EXPECT_EQ(merged.triangles.size(), single.triangles.size());
    EXPECT_TRUE(triangle_set(merged) == triangle_set(single));
    const json a = read_json(tmp / "out/report.json"), b = read_json(tmp / "single/report.json");
    for (const char* k : {"constrained_edges", "vertices_inserted", "vertices_on_points", "points_outside_boundary"})
      EXPECT_EQ(a["constraints"][k], b["constraints"][k]) << k;
    EXPECT_GT(b["constraints"]["points_outside_boundary"].get<int>(), 1500);
    EXPECT_EQ(a["tins"]["delaunay"]["validation"], b["tins"]["delaunay"]["validation"]);
    // The outline and the ponds.
    EXPECT_EQ(b["tins"]["delaunay"]["validation"]["boundary_loops"].get<std::size_t>(), c == kFull ? 31u : c == kIslands ? 34u : 33u);
    for (const char* w : {"delaunay", "optimized"})
      EXPECT_EQ(a["contours"][w]["features"], b["contours"][w]["features"]) << w;
    EXPECT_EQ(ends_inside(merged, tmp / "out/contours-delaunay.geojson"), 0u);
    if (empty_tile) continue;
    // Annealed, the empty TIN too: the merge is valid, with the outline and every pond.
    RunOptions annealed = o;
    annealed.optimize.strategy = Strategy::Anneal;
    tiled_run(annealed, tmp / "job-anneal", tmp / "out-anneal", 40);
    const Validation v = validate(read_tin(tmp / "out-anneal/optimized.ply"), {.terrain = true});
    EXPECT_TRUE(v.ok) << (v.problems.empty() ? "" : v.problems.front());
    EXPECT_EQ(v.boundary_loops, 31u);
  }
}

TEST(TilesWithConstraints, A2DLinePointOutsideThePointsIsRefusedByThePlan) {
  TempDir tmp;
  write_xyz(tmp / "p.xyz", test::random_points(200, 3));  // in a 100 m square
  test::write_file(tmp / "l.geojson", R"({"type": "FeatureCollection", "features": [{"type": "Feature", "properties": {},
      "geometry": {"type": "LineString", "coordinates": [[50, 50], [300, 50]]}}]})");
  TilePlanOptions p;
  p.run = base_options(tmp / "p.xyz", Strategy::None);
  p.run.constraints.breaklines = {tmp / "l.geojson"};
  p.job_dir = tmp / "job";
  const std::string e = test::error_of([&] { plan_tiles(p); });
  EXPECT_NE(e.find("point 2 lies outside the points"), std::string::npos) << e;
  EXPECT_FALSE(fs::exists(tmp / "job/manifest.json"));
  EXPECT_FALSE(fs::exists(tmp / "job/tiles/0.bin"));  // nothing of the job is left
  EXPECT_FALSE(fs::exists(tmp / "job/constraints.bin"));
}

// Lon/lat points (near 0°E: the frame that makes them has lon0 0): the tiles work in the frame `run` chooses,
// and the outputs give the lon/lat back bit for bit.
TEST(TilesLonLat, DelaunayMergeEqualsTheSingleProcessTinInDegrees) {
  TempDir tmp;
  const terrains::RoadParams road{};
  std::vector<Vec3> points = terrains::sample_lidar(terrains::extent(road), 6000, terrains::LidarPattern::Jittered, 5,
                                                    [&](double x, double y) { return terrains::road_height(road, x, y); });
  MetricFrame utm;
  utm.kind = MetricFrame::Kind::Utm;
  utm.zone = 32;
  utm.northp = true;
  from_metric(utm, points);
  write_xyz(tmp / "lonlat.xyz", points);
  RunOptions o = base_options(tmp / "lonlat.xyz", Strategy::None);
  o.read.crs = "EPSG:4326";
  const Tiled t = tiled_run(o, tmp / "job", tmp / "out", 80);
  EXPECT_GE(t.job.tiles.size(), 9u);  // the frame's metres are not exactly the sampling's: a thin extra row or column
  EXPECT_TRUE(t.job.frame.geographic);
  single_run(o, tmp / "single");
  const Tin merged = read_tin(tmp / "out/delaunay.ply"), single = read_tin(tmp / "single/delaunay.ply");
  EXPECT_EQ(merged.triangles.size(), single.triangles.size());
  EXPECT_TRUE(triangle_set(merged) == triangle_set(single));
  std::set<std::pair<double, double>> in, out;
  for (const Vec3& p : points) in.insert({p.x, p.y});
  for (const Vec3& p : merged.vertices) out.insert({p.x, p.y});
  EXPECT_TRUE(in == out);  // bit for bit
  const json a = read_json(tmp / "out/report.json"), b = read_json(tmp / "single/report.json");
  EXPECT_EQ(a["contours"]["delaunay"]["features"], b["contours"]["delaunay"]["features"]);
  EXPECT_LT(rel(a["contours"]["delaunay"]["total_length"], b["contours"]["delaunay"]["total_length"]), 1e-9);
  EXPECT_EQ(a["input"]["frame"], b["input"]["frame"]);
}

// The first input has no CRS (a text file of lon/lat), the second names one (GeoJSON: lon/lat, CRS84). `run`
// takes the first CRS any input has for all of them; the plan must too, though it learns it only at the
// second file, after the first one's points went to its spill.
TEST(TilesLonLat, AFirstFileWithoutACrsTakesTheCrsALaterOneNames) {
  TempDir tmp;
  const MetricFrame utm32 = utm_zone_32n();
  const terrains::RoadParams road{};
  std::vector<Vec3> points = terrains::sample_lidar(terrains::extent(road), 5000, terrains::LidarPattern::Random, 4,
                                                    [&](double x, double y) { return terrains::road_height(road, x, y); });
  from_metric(utm32, points);
  const std::vector<Vec3> first(points.begin(), points.begin() + 2000), second(points.begin() + 2000, points.end());
  write_xyz(tmp / "first.xyz", first);
  std::string features;
  char buf[256];
  for (const Vec3& p : second) {
    std::snprintf(buf, sizeof buf, R"(%s{"type": "Feature", "properties": {}, "geometry": {"type": "Point", "coordinates": [%.17g, %.17g, %.17g]}})",
                  features.empty() ? "" : ",", p.x, p.y, p.z);
    features += buf;
  }
  test::write_file(tmp / "second.geojson", R"({"type": "FeatureCollection", "features": [)" + features + "]}");
  RunOptions o = base_options(tmp / "first.xyz", Strategy::None);
  o.inputs.push_back(tmp / "second.geojson");
  const Tiled t = tiled_run(o, tmp / "job", tmp / "out", 80);
  EXPECT_TRUE(t.job.frame.geographic);
  EXPECT_EQ(describe(t.job.frame.metric), "UTM zone 32N");
  EXPECT_GT(t.job.tiles.size(), 4u);
  single_run(o, tmp / "single");
  const json a = read_json(tmp / "out/report.json"), b = read_json(tmp / "single/report.json");
  EXPECT_EQ(a["input"]["frame"], b["input"]["frame"]);
  EXPECT_EQ(a["input"]["crs"], b["input"]["crs"]);
  const Tin merged = read_tin(tmp / "out/delaunay.ply"), single = read_tin(tmp / "single/delaunay.ply");
  EXPECT_EQ(merged.vertices.size(), points.size());
  EXPECT_TRUE(triangle_set(merged) == triangle_set(single));
}

// Two lon/lat files either side of 12°E, the border of UTM zones 32 and 33: the first file lies in zone 32,
// all the points together have their centre in zone 33. The plan takes `run`'s frame, that of all of them,
// though it reads them one at a time, and the merge is the single run's TIN.
TEST(TilesLonLat, FilesAcrossAZoneBorderAreTiledInTheFrameOfAllOfThem) {
  TempDir tmp;
  const MetricFrame utm32 = utm_zone_32n();
  terrains::RoadParams road{};
  double border = 700000;  // 12°E in zone 32's metres, on the road's middle row of points (the grid's north
  for (int k = 0; k < 3; ++k)  // is not true north there: the latitude of that row depends on the easting)
    border = to_metric(utm32, Vec3{12.0, from_metric(utm32, Vec3{border, road.origin_y + 100, 0}).y, 0}).x;
  road.origin_x = border - 60;  // 60 of the 200 m west of 12°E
  std::vector<Vec3> points = terrains::sample_lidar(terrains::extent(road), 6000, terrains::LidarPattern::Random, 8,
                                                    [&](double x, double y) { return terrains::road_height(road, x, y); });
  std::vector<Vec3> west, east;
  for (const Vec3& p : points) (p.x < border ? west : east).push_back(p);
  from_metric(utm32, west);
  from_metric(utm32, east);
  EXPECT_EQ(describe(metric_frame_for(west)), "UTM zone 32N");
  std::vector<Vec3> both = west;
  both.insert(both.end(), east.begin(), east.end());
  EXPECT_EQ(describe(metric_frame_for(both)), "UTM zone 33N");
  write_xyz(tmp / "west.xyz", west);
  write_xyz(tmp / "east.xyz", east);
  RunOptions o = base_options(tmp / "west.xyz", Strategy::None);
  o.inputs.push_back(tmp / "east.xyz");
  o.read.crs = "EPSG:4326";
  const Tiled t = tiled_run(o, tmp / "job", tmp / "out", 80);
  EXPECT_EQ(describe(t.job.frame.metric), "UTM zone 33N");
  single_run(o, tmp / "single");
  const json a = read_json(tmp / "out/report.json"), b = read_json(tmp / "single/report.json");
  EXPECT_EQ(a["input"]["frame"], b["input"]["frame"]);
  const Tin merged = read_tin(tmp / "out/delaunay.ply"), single = read_tin(tmp / "single/delaunay.ply");
  EXPECT_EQ(merged.vertices.size(), points.size());
  EXPECT_TRUE(triangle_set(merged) == triangle_set(single));
  EXPECT_EQ(a["contours"]["delaunay"]["features"], b["contours"]["delaunay"]["features"]);
}

// 3000 random points on 100 m planned in 3 x 3 tiles of 40 m (tmp/job), with `o` the options for them.
TileJob plan_nine_tiles(const TempDir& tmp, Strategy strategy, RunOptions& o) {
  write_xyz(tmp / "p.xyz", test::random_points(3000, 2, 100.0));
  o = base_options(tmp / "p.xyz", strategy);
  TilePlanOptions p;
  p.run = o;
  p.job_dir = tmp / "job";
  p.tile_size = 40;
  TileJob job = plan_tiles(p);
  EXPECT_EQ(job.tiles.size(), 9u);
  return job;
}

TEST(TilesMerge, RefusesMissingAndFailedTilesAndNamesThem) {
  TempDir tmp;
  RunOptions o;
  const TileJob job = plan_nine_tiles(tmp, Strategy::Greedy, o);
  ASSERT_EQ(job.tiles.size(), 9u);
  for (int id : {0, 1, 2, 4, 5, 6, 7, 8}) run_tile(job, id, o);
  RunOptions m = o;
  m.outdir = tmp / "out";
  std::string e = test::error_of([&] { merge_tiles(job, m); });
  EXPECT_NE(e.find("tile 3 missing"), std::string::npos) << e;
  EXPECT_FALSE(fs::exists(tmp / "out/report.json"));
  // Tile 5's file cut short: its run fails, names the file, and leaves only its marker.
  fs::resize_file(tmp / "job/tiles/5.bin", fs::file_size(tmp / "job/tiles/5.bin") - 7);
  e = test::error_of([&] { run_tile(job, 5, o); });
  EXPECT_NE(e.find("tiles/5.bin"), std::string::npos) << e;
  EXPECT_TRUE(fs::exists(tmp / "job/results/5.failed"));
  e = test::error_of([&] { merge_tiles(job, m); });
  EXPECT_NE(e.find("tile 5 failed"), std::string::npos) << e;
  EXPECT_NE(e.find("tile 3 missing"), std::string::npos) << e;
  EXPECT_EQ(tile_states(job)[5].rfind("failed: ", 0), 0u);
  EXPECT_FALSE(fs::exists(tmp / "out/report.json"));
}

// The plan's estimate counts the first halo. A tile whose halo grows says so once, with the points it loaded.
TEST(TilesMemory, ATileWhoseHaloGrowsWarnsWithThePointsItLoaded) {
  TempDir tmp;
  RunOptions o = base_options(tmp / "lake.xyz", Strategy::None);
  const TileJob job = plan_lake_job(tmp, o);
  std::vector<std::string> warnings;
  int calls = 0;
  RunHooks hooks;
  hooks.warning = [&warnings](const std::string& w) { warnings.push_back(w); };
  // Room for the plan's estimate, asked first; none left once the halo has grown.
  hooks.memory_available = [&calls]() -> std::optional<std::uint64_t> { return calls++ == 0 ? UINT64_MAX : 1000; };
  std::vector<int> grown;
  for (const TileInfo& t : job.tiles) {
    calls = 0;
    const std::size_t before = warnings.size();
    const json s = run_tile(job, t.id, o, hooks);
    if (s["halo_grown"].get<bool>()) {
      grown.push_back(t.id);
      ASSERT_EQ(warnings.size(), before + 1) << "tile " << t.id;
      const std::string head = job.dir + ": tile " + std::to_string(t.id) + " with its halo grown: tinopt tiles run of ";
      EXPECT_EQ(warnings.back().rfind(head, 0), 0u) << warnings.back();
      // It counts every point loaded, more than the tile itself holds.
      const std::size_t n = std::stoul(warnings.back().substr(head.size()));
      EXPECT_GT(n, t.points);
      EXPECT_LE(n, s["points_loaded"].get<std::size_t>());
      EXPECT_NE(warnings.back().find("or plan smaller tiles"), std::string::npos) << warnings.back();
    } else {
      EXPECT_EQ(warnings.size(), before) << "tile " << t.id << ": " << warnings.back();
    }
  }
  EXPECT_GE(grown.size(), 1u);
}

TEST(TilesMemory, RunAndMergeWarnWhenTheirEstimateExceedsTheMemoryAvailable) {
  const std::optional<std::uint64_t> available = memory_available();
  if (!available) GTEST_SKIP() << "this system says nothing of its memory";
  TempDir tmp;
  RunOptions o;
  const TileJob job = plan_nine_tiles(tmp, Strategy::None, o);
  std::vector<std::string> warnings;
  RunHooks hooks;
  hooks.warning = [&warnings](const std::string& w) { warnings.push_back(w); };
  for (const TileInfo& t : job.tiles) run_tile(job, t.id, o, hooks);
  RunOptions m = o;
  m.outdir = tmp / "out";
  merge_tiles(job, m, hooks);
  EXPECT_TRUE(warnings.empty()) << warnings.front();  // 3000 points fit anywhere
  // The same job as if tile 4 and the whole job held a thousand times what this machine has room for.
  const std::size_t huge = static_cast<std::size_t>(*available / kTileBytesPerPoint) * 1000;
  TileJob big_tile = job;
  big_tile.tiles[4].points = huge;
  // The warning comes before any work; then the tile finds that its file does not hold those points.
  EXPECT_NE(test::error_of([&] { run_tile(big_tile, 4, o, hooks); }).find("does not match"), std::string::npos);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_EQ(warnings[0].rfind(job.dir + ": tile 4 needs about ", 0), 0u) << warnings[0];
  EXPECT_NE(warnings[0].find("may be killed for lack of memory"), std::string::npos) << warnings[0];
  run_tile(job, 4, o);  // done again
  TileJob big = job;
  big.points = huge;
  m.overwrite = true;
  merge_tiles(big, m, hooks);
  ASSERT_EQ(warnings.size(), 2u);
  EXPECT_EQ(warnings[1].rfind(job.dir + ": the merge needs about ", 0), 0u) << warnings[1];
  EXPECT_TRUE(fs::exists(tmp / "out/report.json"));  // a warning, not a refusal
}

// The seam pass puts the band back in place and keeps the neighbour table true: sub's own inside it, the
// outside triangles across its boundary found by the edge. It must be the table built from the triangles.
TEST(TilesShare, PuttingABandBackKeepsTheNeighboursTheTrianglesHave) {
  const terrains::RoadParams road{};
  const terrains::Extent e = terrains::extent(road);
  const std::vector<Vec3> points = terrains::sample_lidar(e, 6000, terrains::LidarPattern::Random, 3,
                                                          [&](double x, double y) { return terrains::road_height(road, x, y); });
  Tin tin = triangulate(points).tin;
  ASSERT_EQ(tin.neighbours.size(), tin.triangles.size());
  // A cross of two bands, as the seams of four tiles.
  const double cx = (e.x0 + e.x1) / 2, cy = (e.y0 + e.y1) / 2;
  const VertexTest in_band = [&](const Vec3& p) { return std::abs(p.x - cx) < 15 || std::abs(p.y - cy) < 15; };
  SubTin band = sub_tin(tin, in_band);
  OptimizeOptions oo;
  oo.strategy = Strategy::Greedy;
  oo.locked_edges = locked_edges(band.tin, in_band);
  const Tin before = tin;
  ASSERT_GT(optimize(band.tin, oo).swaps, 20u);
  put_back_into(tin, band);
  Tin rebuilt = tin;
  build_neighbours(rebuilt, "test");
  EXPECT_FALSE(tin.triangles == before.triangles);
  EXPECT_TRUE(tin.neighbours == rebuilt.neighbours);
  EXPECT_TRUE(validate(tin).ok);
  // Nothing locked: triangles on the band's boundary swap too, and the triangles outside must point at
  // whichever triangle of the band now holds their edge.
  Tin loose = before;
  SubTin free_band = sub_tin(loose, in_band);
  oo.locked_edges.clear();
  ASSERT_GT(optimize(free_band.tin, oo).swaps, 20u);
  put_back_into(loose, free_band);
  Tin loose_rebuilt = loose;
  build_neighbours(loose_rebuilt, "test");
  EXPECT_TRUE(loose.neighbours == loose_rebuilt.neighbours);
  // Without the whole TIN's neighbours there is nothing to keep.
  Tin bare = before;
  bare.neighbours.clear();
  put_back_into(bare, band);
  EXPECT_TRUE(bare.neighbours.empty());
  EXPECT_TRUE(bare.triangles == tin.triangles);
}

// Nine Delaunay tiles, every one run and merged once into tmp/out (as the tiles wrote them, they fit); `merge`
// then writes over it.
struct MergedNine {
  TileJob job;
  RunOptions merge;
};
MergedNine merged_nine_tiles(const TempDir& tmp) {
  RunOptions o;
  MergedNine n{plan_nine_tiles(tmp, Strategy::None, o), o};
  for (const TileInfo& t : n.job.tiles) run_tile(n.job, t.id, o);
  n.merge.outdir = tmp / "out";
  EXPECT_NO_THROW(merge_tiles(n.job, n.merge));
  n.merge.overwrite = true;
  return n;
}

// Shares that cannot come from one TIN: a point two tiles use with two positions, or a tile that lost its
// triangles. The merge names the point or the count, and writes nothing.
TEST(TilesMerge, RefusesSharesThatDisagreeOnAPointOrLeaveOneOut) {
  TempDir tmp;
  const auto [job, m] = merged_nine_tiles(tmp);
  ASSERT_EQ(job.tiles.size(), 9u);
  const std::string centre = tmp / "job/results/4/tin.bin", west = tmp / "job/results/3/tin.bin";
  const TileShare kept = read_tile_share(centre), beside = read_tile_share(west);
  // A vertex of the centre tile's triangles that the western tile's triangles use too.
  std::size_t k = 0;
  while (k < kept.ids.size() && !std::binary_search(beside.ids.begin(), beside.ids.end(), kept.ids[k])) ++k;
  ASSERT_LT(k, kept.ids.size());
  TileShare moved = kept;
  moved.vertices[k].z += 0.001;
  write_tile_share(centre, moved);
  fs::remove_all(tmp / "out");
  std::string e = test::error_of([&] { merge_tiles(job, m); });
  const std::uint64_t id = kept.ids[k];
  EXPECT_NE(e.find("two tiles disagree on the coordinates of point " +
                   std::to_string(id & ((std::uint64_t{1} << kTileIdShift) - 1)) + " of tile " +
                   std::to_string(id >> kTileIdShift)), std::string::npos) << e;
  EXPECT_FALSE(fs::exists(tmp / "out/report.json"));
  // The centre tile's share without its triangles (and the points only they used).
  TileShare empty;
  write_tile_share(centre, empty);
  e = test::error_of([&] { merge_tiles(job, m); });
  EXPECT_NE(e.find("distinct points: the tiles do not fit together"), std::string::npos) << e;
  EXPECT_FALSE(fs::exists(tmp / "out/report.json"));
  // Ids out of order: the merge walks the shares' lists side by side, so the reader refuses them, with the
  // place of the first record out of order (32-byte records after the 8-byte magic and the count).
  TileShare swapped = kept;
  ASSERT_GT(swapped.ids.size(), 3u);
  std::swap(swapped.ids[1], swapped.ids[2]);
  write_tile_share(centre, swapped);
  e = test::error_of([&] { merge_tiles(job, m); });
  EXPECT_NE(e.find(centre + ": byte " + std::to_string(16 + 2 * 32) + ": vertex ids not in increasing order"), std::string::npos) << e;
  EXPECT_FALSE(fs::exists(tmp / "out/report.json"));
  write_tile_share(centre, kept);
  ASSERT_NO_THROW(merge_tiles(job, m));
  EXPECT_TRUE(fs::exists(tmp / "out/report.json"));
}

// Contour pieces that do not fit: a tile's piece left out breaks its neighbours' curves inside the TIN. The
// merge names the contours, a place and the tile, and writes nothing; the true pieces merge again.
TEST(TilesMerge, RefusesContourPiecesThatLeaveACurveOpenInsideTheTin) {
  TempDir tmp;
  const auto [job, m] = merged_nine_tiles(tmp);
  ASSERT_EQ(job.tiles.size(), 9u);
  for (const std::string which : {"delaunay", "optimized"}) {
    const std::string path = tmp / ("job/results/4/" + which + ".pieces");
    std::ifstream in(path, std::ios::binary);
    const std::vector<ContourPiece> kept = read_pieces(in, path);
    in.close();
    // The centre tile meets no outline: each of its open pieces ends on seams with its neighbours.
    std::vector<ContourPiece> less = kept;
    const auto open = std::find_if(less.begin(), less.end(), [](const ContourPiece& p) { return !p.closed; });
    ASSERT_NE(open, less.end());
    less.erase(open);
    auto write = [&](const std::vector<ContourPiece>& pieces) {
      std::ofstream out(path, std::ios::binary | std::ios::trunc);
      write_pieces(out, pieces);
    };
    write(less);
    fs::remove_all(tmp / "out");
    const std::string e = test::error_of([&] { merge_tiles(job, m); });
    EXPECT_NE(e.find(std::string("ends of the ") + (which == "delaunay" ? "Delaunay" : "optimised") +
                     " contours stop inside the TIN, the first at level "), std::string::npos) << e;
    EXPECT_NE(e.find(" in tile "), std::string::npos) << e;
    EXPECT_NE(e.find("nothing merged"), std::string::npos) << e;
    EXPECT_FALSE(fs::exists(tmp / "out/report.json"));
    write(kept);
    ASSERT_NO_THROW(merge_tiles(job, m));
    EXPECT_TRUE(fs::exists(tmp / "out/report.json"));
  }
}

// The commands as a user types them; the options given to plan reach every tile.
TEST(TilesCli, PlanRunListMergeRecordTheOptionsAndWriteTheRunOutputs) {
  TempDir tmp;
  write_xyz(tmp / "p.xyz", test::random_points(4000, 3, 100.0));
  auto run = [&](const std::string& args) {
    const test::RunResult r = test::run_tinopt(args, tmp);
    EXPECT_EQ(r.status, 0) << args << "\n" << r.err;
    return r;
  };
  const std::string planned =
      run("tiles plan '" + tmp / "p.xyz" + "' -o '" + tmp / "job" + "' --tile-size 34 --keep-noise --strategy greedy --seed 3 -i 2 --no-html").err;
  EXPECT_NE(planned.find("tinopt: 4000 points in 9 tiles of 34 x 34 (halo "), std::string::npos) << planned;
  EXPECT_NE(planned.find(" GiB per tile run, 0.13 GiB for the merge\n"), std::string::npos) << planned;
  // The default tile of so few points is the whole job: one tile, said so.
  const std::string one = run("tiles plan '" + tmp / "p.xyz" + "' -o '" + tmp / "job1" + "'").err;
  EXPECT_NE(one.find("tinopt: 4000 points in 1 tile of "), std::string::npos) << one;
  const json m = read_json(tmp / "job/manifest.json");
  EXPECT_EQ(m["options"], json({"--keep-noise=true", "--strategy", "greedy", "--seed", "3", "--interval", "2", "--no-html=true"}));
  const std::string ids = run("tiles list '" + tmp / "job" + "'").out;
  EXPECT_EQ(ids, "0\n1\n2\n3\n4\n5\n6\n7\n8\n");
  // Each tile says how far the job is; the merge says whose optimisation time it sums.
  for (int id = 0; id < 9; ++id) {
    const std::string err = run("tiles run '" + tmp / "job" + "' --tile " + std::to_string(id)).err;
    EXPECT_NE(err.find("tile " + std::to_string(id) + ": "), std::string::npos) << err;
    EXPECT_NE(err.find("; " + std::to_string(id + 1) + " of 9 tiles done\n"), std::string::npos) << err;
  }
  EXPECT_NE(run("tiles list --state '" + tmp / "job" + "'").out.find("8\tdone"), std::string::npos);
  const std::string merged = run("tiles merge '" + tmp / "job" + "' -o '" + tmp / "out" + "'").err;
  EXPECT_NE(merged.find(" s (the tiles' and the seam pass's, summed)\n"), std::string::npos) << merged;
  const json r = read_json(tmp / "out/report.json");
  EXPECT_EQ(r["optimize"]["strategy"], "greedy");
  EXPECT_EQ(r["contours"]["interval"], 2.0);
  EXPECT_EQ(r["tiles"]["count"], 9);
  EXPECT_FALSE(fs::exists(tmp / "out/report.html"));  // --no-html, given to plan, reached the merge
  const test::RunResult bad = test::run_tinopt("tiles run '" + tmp / "job" + "' --tile 9", tmp);
  EXPECT_NE(bad.status, 0);
  EXPECT_NE(bad.err.find("tiles 0 to 8"), std::string::npos) << bad.err;
}

}  // namespace
}  // namespace tinopt
