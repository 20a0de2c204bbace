#include <gtest/gtest.h>

#include <algorithm>

#include "triangulate/delaunay.h"
#include "core/error.h"
#include "test_util.h"
#include "core/tin_stats.h"
#include "core/validate.h"

namespace tinopt {
namespace {

// Number of hull vertices, from the boundary edges of the TIN.
std::size_t boundary_edges(const Tin& tin) {
  std::size_t b = 0;
  for (const auto& nb : tin.neighbours) b += std::count(nb.begin(), nb.end(), kNone);
  return b;
}

// In-circle test in long double, with a relative tolerance: enough for random points.
bool strictly_inside_circumcircle(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  auto row = [&](const Vec3& p) {
    const long double x = p.x - d.x, y = p.y - d.y;
    return std::array<long double, 3>{x, y, x * x + y * y};
  };
  const auto A = row(a), B = row(b), C = row(c);
  const long double det = A[0] * (B[1] * C[2] - B[2] * C[1]) - A[1] * (B[0] * C[2] - B[2] * C[0]) +
                          A[2] * (B[0] * C[1] - B[1] * C[0]);
  return det > 1e-12L * (A[2] + B[2] + C[2]) * (A[2] + B[2] + C[2]);
}

TEST(Delaunay, RandomPointsGiveAValidDelaunayTin) {
  const auto pts = test::random_points(3000, 11);
  const TriangulateResult r = triangulate(pts);
  const Tin& tin = r.tin;
  ASSERT_EQ(tin.vertices.size(), pts.size());
  EXPECT_EQ(r.duplicates_merged, 0u);
  const Validation v = validate(tin);
  ASSERT_TRUE(v.ok) << v.problems.front();
  // Euler for a triangulated convex hull with h hull vertices: F = 2V - 2 - h.
  EXPECT_EQ(tin.triangles.size(), 2 * tin.vertices.size() - 2 - boundary_edges(tin));
  // Empty circumcircles: no neighbour's far vertex lies inside a triangle's circle.
  std::size_t violations = 0;
  for (std::size_t t = 0; t < tin.triangles.size(); ++t)
    for (Index i = 0; i < 3; ++i) {
      const Index n = tin.neighbours[t][i];
      if (n == kNone) continue;
      const Index far = tin.triangles[n][neighbour_slot(tin.neighbours[n], static_cast<Index>(t))];
      const Triangle& tri = tin.triangles[t];
      violations += strictly_inside_circumcircle(tin.vertices[tri[0]], tin.vertices[tri[1]], tin.vertices[tri[2]],
                                                 tin.vertices[far]);
    }
  EXPECT_EQ(violations, 0u);
  // Vertices keep input order and exact values (z included).
  for (std::size_t i = 0; i < pts.size(); ++i) ASSERT_EQ(tin.vertices[i], pts[i]);
}

TEST(Delaunay, RegularGridWithCocircularCellsIsValid) {
  std::vector<Vec3> pts;
  for (int j = 0; j < 40; ++j)
    for (int i = 0; i < 40; ++i) pts.push_back({500000.0 + i, 5400000.0 + j, double((i * j) % 7)});
  const TriangulateResult r = triangulate(pts);
  const Validation v = validate(r.tin);
  ASSERT_TRUE(v.ok) << v.problems.front();
  EXPECT_EQ(r.tin.triangles.size(), 2u * 39 * 39);
  const TinStats s = compute_stats(r.tin);
  EXPECT_DOUBLE_EQ(s.xy_area, 39.0 * 39.0);
  EXPECT_EQ(s.boundary_edges, 4u * 39);
}

TEST(Delaunay, UtmCoordinatesKeepFullPrecision) {
  auto pts = test::random_points(500, 5);
  for (Vec3& p : pts) p = {p.x + 512345.678901, p.y + 5412345.123456, p.z + 250.125};
  const TriangulateResult r = triangulate(pts);
  ASSERT_TRUE(validate(r.tin).ok);
  for (std::size_t i = 0; i < pts.size(); ++i) ASSERT_EQ(r.tin.vertices[i], pts[i]);
}

TEST(Delaunay, RejectsTooFewPoints) {
  EXPECT_THROW(triangulate({{0, 0, 0}, {1, 0, 0}}), Error);
  try {
    triangulate({{0, 0, 0}, {1, 0, 0}, {1, 0, 3}, {0, 0, 2}});
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("at least 3 distinct points"), std::string::npos) << e.what();
  }
}

TEST(Delaunay, RejectsCollinearPoints) {
  std::vector<Vec3> pts;
  for (int i = 0; i < 100; ++i) pts.push_back({1.0 * i, 2.0 * i + 1, 0.5 * i});
  try {
    triangulate(pts);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("collinear"), std::string::npos) << e.what();
  }
}

TEST(Delaunay, NearlyCollinearPointsStillTriangulateExactly) {
  // Points on a line at UTM scale plus one point off it by a hair: exact predicates must see the triangle.
  std::vector<Vec3> pts;
  for (int i = 0; i < 50; ++i) pts.push_back({500000.0 + 0.125 * i, 5400000.0 + 0.125 * i, 0});  // exactly collinear
  pts.push_back({500000.0 + 2.0, 5400000.0 + 2.0 + 1e-9, 1});
  const TriangulateResult r = triangulate(pts);
  const Validation v = validate(r.tin);
  EXPECT_TRUE(v.ok) << v.problems.front();
  EXPECT_EQ(r.tin.triangles.size(), 49u);
}

TEST(Delaunay, ReportsProgress) {
  double last = -1;
  bool monotone = true;
  triangulate(test::random_points(20000, 9), {}, [&](double f) {
    monotone = monotone && f >= last;
    last = f;
  });
  EXPECT_TRUE(monotone);
  EXPECT_EQ(last, 1.0);
}

}  // namespace
}  // namespace tinopt
