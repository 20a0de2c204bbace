// The constrained TIN: breaklines as chains of edges, crossings, draping, boundary rings with holes,
// max_edge. Real-looking data: jittered random points far from the origin, lines through no point.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "contour/contour.h"
#include "core/error.h"
#include "core/predicates.h"
#include "core/tin_sample.h"
#include "core/tin_stats.h"
#include "core/validate.h"
#include "mesh_fixtures.h"
#include "triangulate/delaunay.h"

namespace tinopt {
namespace {

constexpr double kX0 = 500123.4, kY0 = 5400321.7;

double height(double x, double y) { return 100 + 0.05 * (x - kX0) + 0.02 * (y - kY0); }

// n jittered random points over [0, size]^2 from (kX0, kY0), z on a tilted plane, minus those `skip` rejects.
template <class Skip>
std::vector<Vec3> field(std::size_t n, std::uint64_t seed, double size, Skip skip) {
  Rng rng(seed);
  std::vector<Vec3> p;
  while (p.size() < n) {
    const double x = kX0 + rng.uniform(0, size), y = kY0 + rng.uniform(0, size);
    if (!skip(x - kX0, y - kY0)) p.push_back({x, y, height(x, y)});
  }
  // The corners, so that every line below is inside the points.
  for (double cx : {0.0, size})
    for (double cy : {0.0, size}) p.push_back({kX0 + cx, kY0 + cy, height(kX0 + cx, kY0 + cy)});
  return p;
}
std::vector<Vec3> field(std::size_t n, std::uint64_t seed, double size = 100) {
  return field(n, seed, size, [](double, double) { return false; });
}

Vec3 at(double u, double v, double z) { return {kX0 + u, kY0 + v, z}; }

std::string first_problem(const Validation& v) { return v.problems.empty() ? "" : v.problems.front(); }

void expect_chains(const TriangulateResult& r, const std::vector<Vec3>& line) {
  EXPECT_EQ(test::chain_problem(r, line), "");
}

TEST(Constrained, WithoutConstraintsItIsTheDelaunayTin) {
  const std::vector<Vec3> pts = field(2000, 1);
  TriangulateOptions keep_hull;
  keep_hull.sliver_ratio = 0;  // hull slivers are test_hull_slivers.cpp's
  const TriangulateResult d = triangulate(pts), c = triangulate(pts, Constraints{}, keep_hull);
  EXPECT_EQ(c.tin.triangles, d.tin.triangles);
  EXPECT_EQ(c.tin.neighbours, d.tin.neighbours);
  EXPECT_TRUE(c.constrained_edges.empty());
}

TEST(Constrained, EverySegmentOfCrossingBreaklinesIsAChainOfEdges) {
  const std::vector<Vec3> pts = field(3000, 2);
  Constraints c;
  // A kerb zig-zagging across the field and a ditch crossing it three times; they pass through no point.
  c.breaklines.push_back({{at(5.31, 10.2, 101), at(40.7, 80.3, 104), at(60.1, 20.9, 103), at(95.2, 90.4, 108)}, true, "kerb"});
  c.breaklines.push_back({{at(3.3, 50.6, 102.5), at(97.9, 55.2, 106.5)}, true, "ditch"});
  const TriangulateResult r = triangulate(pts, c);
  const Validation v = validate(r.tin);
  ASSERT_TRUE(v.ok) << first_problem(v);
  EXPECT_EQ(r.constraint_vertices, 6u);
  EXPECT_EQ(r.intersection_vertices, 3u);
  EXPECT_GT(r.intersection_z_spread, 0.1);  // the two lines disagree where they cross: said so
  for (const ConstraintLine& l : c.breaklines) expect_chains(r, l.points);
  // The lines' own points keep their heights.
  for (const ConstraintLine& l : c.breaklines)
    for (const Vec3& p : l.points) {
      const auto it = std::find_if(r.tin.vertices.begin(), r.tin.vertices.end(),
                                   [&](const Vec3& q) { return q.x == p.x && q.y == p.y; });
      ASSERT_NE(it, r.tin.vertices.end());
      EXPECT_EQ(it->z, p.z);
    }
}

TEST(Constrained, ACrossingTakesTheMeanOfTheTwoLinesHeights) {
  const std::vector<Vec3> pts = field(500, 3);
  Constraints c;
  c.breaklines.push_back({{at(20, 20, 100), at(80, 80, 106)}, true, "a"});  // 103 at (50, 50)
  c.breaklines.push_back({{at(20, 80, 110), at(80, 20, 110)}, true, "b"});  // 110 there
  const TriangulateResult r = triangulate(pts, c);
  ASSERT_EQ(r.intersection_vertices, 1u);
  const Vec3& x = r.tin.vertices.back();  // crossings come last
  EXPECT_NEAR(x.x, kX0 + 50, 1e-6);
  EXPECT_NEAR(x.y, kY0 + 50, 1e-6);
  EXPECT_NEAR(x.z, 106.5, 1e-6);
  EXPECT_NEAR(r.intersection_z_spread, 7, 1e-6);
  EXPECT_TRUE(validate(r.tin).ok);
}

TEST(Constrained, A2DLineTakesItsHeightsFromThePoints) {
  const std::vector<Vec3> pts = field(1000, 4);
  const Tin delaunay = triangulate(pts).tin;
  Constraints c;
  c.breaklines.push_back({{at(10.5, 10.5, 0), at(50.25, 70.125, 0), at(90.5, 30.5, 0)}, false, "2d"});
  const TriangulateResult r = triangulate(pts, c);
  EXPECT_EQ(r.draped_vertices, 3u);
  for (const Vec3& p : c.breaklines[0].points) {
    const auto it = std::find_if(r.tin.vertices.begin(), r.tin.vertices.end(),
                                 [&](const Vec3& q) { return q.x == p.x && q.y == p.y; });
    ASSERT_NE(it, r.tin.vertices.end());
    EXPECT_NEAR(it->z, height(p.x, p.y), 1e-9);  // the points lie on a plane: the TIN is exact
    EXPECT_NEAR(it->z, sample_grid(delaunay, Grid{p.x, p.y, 1, 1, 1, 1})[0], 1e-9);
  }
  expect_chains(r, c.breaklines[0].points);
}

TEST(Constrained, A2DLineOutsideThePointsIsAnErrorNamingIt) {
  Constraints c;
  c.breaklines.push_back({{at(10, 10, 0), at(150, 10, 0)}, false, "lines.gpkg: layer kerbs, feature 7"});
  try {
    triangulate(field(200, 5), c);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("lines.gpkg: layer kerbs, feature 7: point 2 lies outside"), std::string::npos)
        << e.what();
  }
}

TEST(Constrained, ABoundaryWithAHoleClipsTheTin) {
  std::vector<Vec3> pts = field(4000, 6);
  Constraints c;
  // An outer ring (a pentagon, counter-clockwise) and a hole (clockwise: the orientation does not matter).
  const std::vector<Vec3> outer{at(10.1, 5.3, 0), at(90.7, 12.2, 0), at(95.3, 70.9, 0), at(50.2, 96.1, 0), at(4.9, 60.4, 0)};
  const std::vector<Vec3> hole{at(40.3, 40.1, 0), at(40.6, 60.2, 0), at(60.8, 60.4, 0), at(60.2, 40.7, 0)};
  c.boundary.push_back({outer, false, "outer"});
  c.boundary.push_back({hole, false, "hole"});
  const TriangulateResult r = triangulate(pts, c);
  const Validation v = validate(r.tin);
  ASSERT_TRUE(v.ok) << first_problem(v);
  EXPECT_EQ(v.components, 1u);
  EXPECT_EQ(v.holes, 1u);
  expect_chains(r, {outer[0], outer[1], outer[2], outer[3], outer[4], outer[0]});
  expect_chains(r, {hole[0], hole[1], hole[2], hole[3], hole[0]});
  // Even-odd point-in-polygon, independent of the code under test.
  auto inside = [](const std::vector<Vec3>& ring, double x, double y) {
    bool in = false;
    for (std::size_t i = 0, j = ring.size() - 1; i < ring.size(); j = i++)
      if ((ring[i].y > y) != (ring[j].y > y) &&
          x < (ring[j].x - ring[i].x) * (y - ring[i].y) / (ring[j].y - ring[i].y) + ring[i].x)
        in = !in;
    return in;
  };
  for (const Triangle& t : r.tin.triangles) {
    const Vec3 &a = r.tin.vertices[t[0]], &b = r.tin.vertices[t[1]], &d = r.tin.vertices[t[2]];
    const double x = (a.x + b.x + d.x) / 3, y = (a.y + b.y + d.y) / 3;
    EXPECT_TRUE(inside(outer, x, y) && !inside(hole, x, y)) << x - kX0 << " " << y - kY0;
  }
  std::size_t outside = 0;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const bool kept = inside(outer, pts[i].x, pts[i].y) && !inside(hole, pts[i].x, pts[i].y);
    outside += !kept;
    EXPECT_EQ(r.vertex_of_input[i] != kNone, kept) << i;
  }
  EXPECT_EQ(r.points_outside, outside);
  EXPECT_GT(outside, 500u);
  // Clipped exactly along the rings: the plan area is the polygon's.
  auto area = [](const std::vector<Vec3>& ring) {
    double a = 0;
    for (std::size_t i = 0, j = ring.size() - 1; i < ring.size(); j = i++)
      a += (ring[j].x - kX0) * (ring[i].y - kY0) - (ring[i].x - kX0) * (ring[j].y - kY0);
    return std::fabs(a) / 2;
  };
  EXPECT_NEAR(compute_stats(r.tin).xy_area, area(outer) - area(hole), 1e-6);

  // Height curves stop at the rings: no contour point lies outside, or inside the hole, beyond rounding.
  auto distance_to_ring = [](const std::vector<Vec3>& ring, double x, double y) {
    double best = INFINITY;
    for (std::size_t i = 0, j = ring.size() - 1; i < ring.size(); j = i++) {
      const double dx = ring[i].x - ring[j].x, dy = ring[i].y - ring[j].y;
      const double t = std::clamp(((x - ring[j].x) * dx + (y - ring[j].y) * dy) / (dx * dx + dy * dy), 0.0, 1.0);
      best = std::min(best, std::hypot(x - ring[j].x - t * dx, y - ring[j].y - t * dy));
    }
    return best;
  };
  std::vector<double> levels;
  for (double z = 101; z < 107; z += 0.5) levels.push_back(z);
  const std::vector<ContourLine> lines = contour(r.tin, levels);
  ASSERT_GT(lines.size(), 10u);
  std::size_t ends_on_rings = 0;
  for (const ContourLine& l : lines) {
    for (const Vec3& q : l.points) {
      const bool on_ring = std::min(distance_to_ring(outer, q.x, q.y), distance_to_ring(hole, q.x, q.y)) < 1e-6;
      EXPECT_TRUE(on_ring || (inside(outer, q.x, q.y) && !inside(hole, q.x, q.y))) << q.x - kX0 << " " << q.y - kY0;
    }
    if (!l.closed)
      ends_on_rings += distance_to_ring(outer, l.points.front().x, l.points.front().y) < 1e-6 ||
                       distance_to_ring(hole, l.points.front().x, l.points.front().y) < 1e-6;
  }
  EXPECT_EQ(ends_on_rings, lines.size());  // a plane's curves are all open, cut by the rings
}

TEST(Constrained, MaxEdgeOpensALake) {
  // Points 1 m apart on average, none in a lake of radius 15 m: only long triangles bridge it.
  auto in_lake = [](double u, double v) { return std::hypot(u - 50, v - 50) < 15; };
  const std::vector<Vec3> pts = field(8000, 7, 100, in_lake);
  TriangulateOptions o;
  o.max_edge = 5;
  const TriangulateResult r = triangulate(pts, Constraints{}, o);
  const Validation v = validate(r.tin);
  ASSERT_TRUE(v.ok) << first_problem(v);
  // The lake, and small bays along the random outline that a kept triangle closed: these are holes too.
  EXPECT_GE(v.holes, 1u);
  EXPECT_TRUE(std::isnan(sample_grid(r.tin, Grid{kX0 + 50, kY0 + 50, 1, 1, 1, 1})[0]));
  EXPECT_EQ(v.unused_vertices, 0u);  // every point stays in the TIN
  EXPECT_GT(r.max_edge_removed, 20u);
  for (const Triangle& t : r.tin.triangles) {
    const Vec3 &a = r.tin.vertices[t[0]], &b = r.tin.vertices[t[1]], &d = r.tin.vertices[t[2]];
    const double u = (a.x + b.x + d.x) / 3 - kX0, w = (a.y + b.y + d.y) / 3 - kY0;
    EXPECT_FALSE(std::hypot(u - 50, w - 50) < 14) << "a triangle in the lake at " << u << " " << w;
  }
  // Without max_edge the lake is bridged.
  EXPECT_EQ(validate(triangulate(pts).tin).holes, 0u);
}

TEST(Constrained, MaxEdgeSplitsLongSegmentsInsteadOfCuttingTheLineAway) {
  const std::vector<Vec3> pts = field(8000, 9);
  Constraints c;
  c.breaklines.push_back({{at(5.5, 7.25, 101), at(93.5, 91.75, 109)}, true, "long"});  // 122 m in one segment
  TriangulateOptions o;
  o.max_edge = 6;  // points about 1.1 m apart: only the line's own long edges and the outline exceed it
  const TriangulateResult r = triangulate(pts, c, o);
  const Validation v = validate(r.tin);
  ASSERT_TRUE(v.ok) << first_problem(v);
  EXPECT_EQ(r.split_vertices, 20u);  // ceil(122 / 6) = 21 pieces
  EXPECT_EQ(test::chain_problem(r, c.breaklines[0].points), "");
  // Nothing opened along the line (the random outline may open small bays: not tested here).
  std::size_t gaps = 0;
  for (int k = 5; k <= 95; ++k)
    for (double side : {-0.5, 0.5}) {
      const double u = 5.5 + 88 * k / 100.0 + side, w = 7.25 + 84.5 * k / 100.0 - side;
      gaps += std::isnan(sample_grid(r.tin, Grid{kX0 + u, kY0 + w, 1, 1, 1, 1})[0]);
    }
  EXPECT_EQ(gaps, 0u);
  // The added vertices lie on the 3D line.
  for (std::size_t i = r.tin.vertices.size() - r.split_vertices; i < r.tin.vertices.size(); ++i) {
    const Vec3& q = r.tin.vertices[i];
    EXPECT_NEAR(q.z, 101 + 8 * (q.x - kX0 - 5.5) / 88, 1e-9);
  }
}

TEST(Constrained, MaxEdgeNeverLeavesAPointOutOrPinchesTheTin) {
  // Sparse random points: many long triangles, some of which must stay.
  const std::vector<Vec3> pts = field(300, 8);
  TriangulateOptions o;
  o.max_edge = 6;
  const TriangulateResult r = triangulate(pts, Constraints{}, o);
  const Validation v = validate(r.tin);
  EXPECT_TRUE(v.ok) << first_problem(v);
  EXPECT_EQ(v.unused_vertices, 0u);
  EXPECT_GT(r.max_edge_removed, 0u);
  EXPECT_GT(r.max_edge_kept, 0u);
}

// Tiles drape a 2D line on their own part of the TIN: the height must not depend on the order CGAL lists a
// triangle's corners in, nor on which of the two triangles beside an edge a point on it was found in.

// Tiled runs give a crossing a global id and need its bits to be the same in every tile, whatever points the
// tile loaded around it (pipeline/tiles.h). CGAL computes it from the two input segments, and again exactly
// when that point falls outside the triangles beside it, which depend on the points. Nearly parallel lines
// are where the two could differ: angles of 1e-5 to 1e-9 rad, with and without 400 points within 5 mm.
TEST(Constrained, ACrossingHasTheSameBitsWhateverPointsLieAroundIt) {
  auto crossing = [](const TriangulateResult& r) {
    for (std::size_t v = 0; v < r.tin.vertices.size(); ++v)
      if (r.constraint_vertex_number[v] >= static_cast<std::int64_t>(r.line_points)) return r.tin.vertices[v];
    return Vec3{0, 0, 0};
  };
  for (std::uint64_t seed = 1; seed <= 100; ++seed) {
    Rng rng(seed);
    const std::vector<Vec3> sparse = field(300, seed);
    const double angle = std::pow(10.0, -rng.uniform(5, 9));
    const double cx = rng.uniform(40, 60), cy = rng.uniform(40, 60);
    Constraints c;
    c.breaklines.push_back({{at(cx - 30, cy - 30, 101), at(cx + 30, cy + 30, 102)}, true, "a"});
    c.breaklines.push_back({{at(cx - 30, cy - 30 + 41 * angle, 101), at(cx + 30, cy + 30 - 30 * angle, 102)}, true, "b"});
    std::vector<Vec3> dense = sparse;
    for (int k = 0; k < 400; ++k) {
      const double x = kX0 + cx + rng.uniform(-0.005, 0.005), y = kY0 + cy + rng.uniform(-0.005, 0.005);
      dense.push_back({x, y, height(x, y)});
    }
    const TriangulateResult a = triangulate(sparse, c), b = triangulate(dense, c);
    ASSERT_EQ(a.intersection_vertices, 1u) << "seed " << seed;
    ASSERT_EQ(b.intersection_vertices, 1u) << "seed " << seed;
    const Vec3 pa = crossing(a), pb = crossing(b);
    EXPECT_TRUE(pa.x == pb.x && pa.y == pb.y) << "seed " << seed << ", angle " << angle;
    EXPECT_NE(pa.x, 0);
  }
}

TEST(HeightOn, TheSameBitsForEveryCornerOrderAndFromBothSidesOfAnEdge) {
  const Vec3 a{512345.123, 5401234.567, 101.3}, b{512351.789, 5401236.001, 97.7}, c{512347.5, 5401241.25, 103.9},
             d{512353.25, 5401242.75, 99.1};  // b-c is the edge the two triangles share
  std::size_t differ = 0;
  for (int k = 0; k <= 100; ++k) {
    const double f = k / 100.0;
    const double x = b.x + f * (c.x - b.x), y = b.y + f * (c.y - b.y);  // on the shared edge (rounded)
    const double inside_x = (a.x + b.x + c.x) / 3 + f, inside_y = (a.y + b.y + c.y) / 3 - f / 2;
    const double z1 = height_on({a, b, c}, x, y), z2 = height_on({c, a, b}, x, y), z3 = height_on({b, a, c}, x, y);
    const double z4 = height_on({b, d, c}, x, y), z5 = height_on({d, c, b}, x, y);
    EXPECT_EQ(z1, z2);
    EXPECT_EQ(z1, z3);
    if (orient2d(b, c, {x, y, 0}) == 0) {
      EXPECT_EQ(z1, z4) << k;
      EXPECT_EQ(z4, z5) << k;
    }
    const double i1 = height_on({a, b, c}, inside_x, inside_y), i2 = height_on({c, b, a}, inside_x, inside_y);
    EXPECT_EQ(i1, i2);
    differ += i1 != height_on({b, c, a}, inside_x, inside_y);
    EXPECT_NEAR(z1, b.z + f * (c.z - b.z), 1e-9);
  }
  EXPECT_EQ(differ, 0u);
  EXPECT_EQ(height_on({a, b, c}, a.x, a.y), a.z);  // a corner gives its own height
}

}  // namespace
}  // namespace tinopt
