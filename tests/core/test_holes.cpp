// A TIN with a hole (a lake) and a second component: what stats, sampling and rasterize make of it.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "contour/contour.h"
#include "core/rasterize.h"
#include "core/tin_sample.h"
#include "core/tin_stats.h"
#include "core/validate.h"
#include "mesh_fixtures.h"

namespace tinopt {
namespace {

constexpr double kX0 = 512345.0, kY0 = 5401234.0;

// 8x8 unit cells with a 4x4 lake in the middle (x, y in [2, 6] from the corner), and a 2x2 island of
// unit cells 1 m east of its east side: 48 + 4 m² of plane z = dx / 10 + dy / 20.
Tin lake_and_island() {
  Tin tin;
  test::add_grid(tin, kX0, kY0, 8, 1, [](int i, int j) { return i >= 2 && i <= 5 && j >= 2 && j <= 5; });
  test::drop_unused_vertices(tin);
  test::add_grid(tin, kX0 + 9, kY0, 2, 1);
  build_neighbours(tin);
  // The island's plane continues the main one's, so one formula gives every height.
  for (std::size_t v = tin.vertices.size() - 9; v < tin.vertices.size(); ++v)
    tin.vertices[v].z = (tin.vertices[v].x - kX0) / 10 + (tin.vertices[v].y - kY0) / 20;
  return tin;
}

bool in_lake(double x, double y) { return x > kX0 + 2 && x < kX0 + 6 && y > kY0 + 2 && y < kY0 + 6; }

TEST(Holes, TheFixtureIsValid) {
  const Validation v = validate(lake_and_island());
  EXPECT_TRUE(v.ok) << (v.problems.empty() ? "" : v.problems.front());
  EXPECT_EQ(v.components, 2u);
  EXPECT_EQ(v.holes, 1u);
}

TEST(Holes, StatsCountOnlyTheLand) {
  const TinStats s = compute_stats(lake_and_island());
  EXPECT_DOUBLE_EQ(s.xy_area, 48 + 4);
  EXPECT_EQ(s.faces, 2u * (48 + 4));
}

TEST(Holes, SamplingAndRasterizeLeaveTheLakeAndTheGapEmpty) {
  const Tin tin = lake_and_island();
  const RasterGrid grid = raster_grid_for(tin, 0.5);
  std::size_t data = 0, wrong = 0, in_water = 0;
  rasterize(tin, grid, -9999.f, 7, [&](std::size_t row0, std::size_t rows, const float* values) {
    for (std::size_t r = 0; r < rows; ++r)
      for (std::size_t i = 0; i < grid.width; ++i) {
        const float z = values[r * grid.width + i];
        if (z == -9999.f) continue;
        ++data;
        const double x = grid.xmin + (static_cast<double>(i) + 0.5) * grid.res;
        const double y = grid.ymax - (static_cast<double>(row0 + r) + 0.5) * grid.res;
        in_water += in_lake(x, y) || (x > kX0 + 8 && x < kX0 + 9);
        wrong += std::fabs(z - ((x - kX0) / 10 + (y - kY0) / 20)) > 1e-4;
      }
  });
  EXPECT_EQ(data, (48u + 4u) * 4u);  // four pixel centres per square metre of land
  EXPECT_EQ(in_water, 0u);
  EXPECT_EQ(wrong, 0u);
  const std::vector<double> z = sample_grid(tin, Grid{kX0 + 4, kY0 + 4, 1, 1, 1, 1});
  EXPECT_TRUE(std::isnan(z[0]));  // the middle of the lake
}

TEST(Holes, ContoursStopAtTheShore) {
  const Tin tin = lake_and_island();
  // dx / 10 + dy / 20 = 0.5 runs from (5, 0) to (1, 8) across the lake: two pieces, one each side.
  const std::vector<ContourLine> lines = contour(tin, {0.5});
  ASSERT_EQ(lines.size(), 2u);
  for (const ContourLine& l : lines) {
    EXPECT_FALSE(l.closed);
    for (const Vec3& p : l.points) EXPECT_FALSE(in_lake(p.x, p.y)) << p.x - kX0 << " " << p.y - kY0;
  }
  // 1.0 crosses the main grid east of the lake and the island, in one piece each: none across the gap.
  const std::vector<ContourLine> east = contour(tin, {1.0});
  ASSERT_EQ(east.size(), 2u);
  for (const ContourLine& l : east) {
    const bool island = l.points.front().x > kX0 + 8.5;
    for (const Vec3& p : l.points) EXPECT_EQ(p.x > kX0 + 8.5, island);
  }
}

}  // namespace
}  // namespace tinopt
