// The default hull-sliver rule (TriangulateOptions::sliver_ratio, triangulate/trim.h): the slivers of nearly
// collinear outline points go, no true triangle and no point does.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/validate.h"
#include "crs/crs.h"
#include "crs/frame.h"
#include "terrains.h"
#include "triangulate/delaunay.h"

namespace tinopt {
namespace {

TriangulateResult tin_of(std::vector<Vec3> points, double sliver_ratio) {
  TriangulateOptions o;
  o.sliver_ratio = sliver_ratio;
  return triangulate(std::move(points), Constraints{}, o);
}

// Valid, every point a vertex of some triangle.
void expect_every_point_in(const TriangulateResult& r, std::size_t points) {
  const Validation v = validate(r.tin);
  EXPECT_TRUE(v.ok) << (v.problems.empty() ? "" : v.problems.front());
  EXPECT_EQ(v.unused_vertices, 0u);
  EXPECT_EQ(r.tin.vertices.size(), points);
}

TEST(HullSlivers, ALonLatGridGetsExactlyItsOwnTriangles) {
  const int nx = 100, ny = 80;
  std::vector<Vec3> p;
  for (int r = 0; r < ny; ++r)
    for (int c = 0; c < nx; ++c) p.push_back({11.0 + c / 1200.0, 47.5 - r / 1200.0, 100 + 0.01 * c});
  prepare_for_geometry(p, crs_from_user_input("EPSG:4326"));  // the border is curved in metres
  const TriangulateResult hull = tin_of(p, 0), clean = tin_of(p, TriangulateOptions{}.sliver_ratio);
  EXPECT_GT(hull.tin.triangles.size(), 2u * (nx - 1) * (ny - 1));
  EXPECT_EQ(clean.tin.triangles.size(), 2u * (nx - 1) * (ny - 1));
  EXPECT_EQ(clean.slivers_removed, hull.tin.triangles.size() - clean.tin.triangles.size());
  expect_every_point_in(clean, p.size());
}

TEST(HullSlivers, ARotatedGridRoundedToMillimetresGetsExactlyItsOwnTriangles) {
  const int n = 120;
  const double a = std::acos(-1.0) / 6;
  std::vector<Vec3> p;
  for (int r = 0; r < n; ++r)
    for (int c = 0; c < n; ++c)
      p.push_back({500000 + std::round((c * std::cos(a) - r * std::sin(a)) * 1000) / 1000,
                   5400000 + std::round((c * std::sin(a) + r * std::cos(a)) * 1000) / 1000, 0});
  const TriangulateResult r = tin_of(p, TriangulateOptions{}.sliver_ratio);
  EXPECT_EQ(r.tin.triangles.size(), 2u * (n - 1) * (n - 1));
  expect_every_point_in(r, p.size());
}

TEST(HullSlivers, TheAnalyticTerrainsLoseNoTriangle) {
  for (const std::vector<Vec3>& p : {terrains::sample_road({}), terrains::sample_roof({})}) {
    const TriangulateResult hull = tin_of(p, 0), clean = tin_of(p, TriangulateOptions{}.sliver_ratio);
    EXPECT_EQ(clean.tin.triangles, hull.tin.triangles);
    EXPECT_EQ(clean.slivers_removed, 0u);
  }
}

TEST(HullSlivers, OnlyTheFlatOneGoesAndEveryPointStays) {
  // A square with a point 1 mm inside its bottom edge (a sliver) and one 0.2 m inside its top edge (a
  // thin but true triangle: 2 % of its 10 m base).
  const std::vector<Vec3> p{{0, 0, 0}, {10, 0, 0}, {10, 10, 0}, {0, 10, 0}, {5, 0.001, 1}, {5, 9.8, 1}};
  const TriangulateResult hull = tin_of(p, 0), clean = tin_of(p, TriangulateOptions{}.sliver_ratio);
  EXPECT_EQ(clean.slivers_removed, 1u);
  EXPECT_EQ(clean.tin.triangles.size(), hull.tin.triangles.size() - 1);
  expect_every_point_in(clean, p.size());
}

TEST(HullSlivers, ALoneFlatTriangleStays) {
  const std::vector<Vec3> p{{0, 0, 0}, {10, 0, 0}, {5, 0.0001, 0}};
  const TriangulateResult r = tin_of(p, TriangulateOptions{}.sliver_ratio);
  EXPECT_EQ(r.tin.triangles.size(), 1u);  // its corners have no other triangle
  expect_every_point_in(r, 3);
}

}  // namespace
}  // namespace tinopt
