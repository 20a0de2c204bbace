// Tests of the analytic test terrains (tools/terrains.h) and of the committed testdata/ files.
#include <gtest/gtest.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "terrains.h"

namespace {

using tinopt::Vec3;
namespace tt = tinopt::terrains;

// Local coordinates: the same terrain without the UTM-sized origin, for tight finite differences.
tt::RoadParams local_road() {
  tt::RoadParams p;
  p.origin_x = 0;
  p.origin_y = 0;
  return p;
}

tt::RoofParams local_roof() {
  tt::RoofParams p;
  p.origin_x = 0;
  p.origin_y = 0;
  return p;
}

struct Normal {
  double nx, ny;
};
Normal road_normal(const tt::RoadParams& p) {
  const double a = p.angle_deg * std::numbers::pi / 180.0;
  return {std::cos(a), -std::sin(a)};
}

// Height at (s, d) evaluated through the public world-coordinate function.
double z_sd(const tt::RoadParams& p, double s, double d) { return tt::road_point(p, s, d).z; }

bool inside_local(const tt::RoadParams& p, double s, double d) {
  const Vec3 q = tt::road_point(p, s, d);
  return tt::contains(tt::extent(p), q.x, q.y);
}

double min_xy_separation(std::vector<Vec3> pts) {
  std::sort(pts.begin(), pts.end(),
            [](const Vec3& a, const Vec3& b) { return a.x < b.x || (a.x == b.x && a.y < b.y); });
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < pts.size(); ++i)
    for (std::size_t j = i + 1; j < pts.size() && pts[j].x - pts[i].x < best; ++j)
      best = std::min(best, std::hypot(pts[j].x - pts[i].x, pts[j].y - pts[i].y));
  return best;
}

// ---------------------------------------------------------------------------------------------------

TEST(TerrainsRng, SeedingIsSplitmix64) {
  // Reference splitmix64 outputs for seed 1234567 (Vigna's splitmix64.c, as on Rosetta Code).
  const tt::Rng r(1234567);
  EXPECT_EQ(r.s[0], 6457827717110365317ULL);
  EXPECT_EQ(r.s[1], 3203168211198807973ULL);
  EXPECT_EQ(r.s[2], 9817491932198370423ULL);
  EXPECT_EQ(r.s[3], 4593380528125082431ULL);
}

TEST(TerrainsRng, Xoshiro256StarStarStep) {
  // One step written out from the reference algorithm, on a hand-picked state.
  tt::Rng r(0);
  r.s[0] = 1;
  r.s[1] = 2;
  r.s[2] = 3;
  r.s[3] = 4;
  EXPECT_EQ(r.next(), 11520ULL);  // rotl(2 * 5, 7) * 9
  EXPECT_EQ(r.s[0], 7ULL);        // s0 ^ (s3 ^ s1) = 1 ^ 6
  EXPECT_EQ(r.s[1], 0ULL);        // s1 ^ (s2 ^ s0) = 2 ^ 2
  EXPECT_EQ(r.s[2], 262146ULL);   // (s2 ^ s0) ^ (s1 << 17) = 2 ^ 262144
  EXPECT_EQ(r.s[3], 211106232532992ULL);  // rotl(s3 ^ s1, 45) = 6 << 45
}

TEST(TerrainsRng, DeterministicAndUniform) {
  tt::Rng a(42), b(42), c(43);
  bool differs = false;
  double sum = 0;
  const int n = 100000;
  for (int i = 0; i < n; ++i) {
    const double u = a.uniform();
    ASSERT_EQ(u, b.uniform());
    differs |= u != c.uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    sum += u;
  }
  EXPECT_TRUE(differs);
  EXPECT_NEAR(sum / n, 0.5, 0.005);
}

// ---------------------------------------------------------------------------------------------------

TEST(TerrainsRoad, FlatAcrossTheRoad) {
  const auto p = local_road();
  for (double s = -100; s <= 100; s += 7.3) {
    const double r = tt::road_level(p, s);
    for (double d = -0.5 * p.width; d <= 0.5 * p.width; d += 0.25)
      EXPECT_NEAR(z_sd(p, s, d), r, 1e-9) << "s=" << s << " d=" << d;
  }
  // The centreline follows the constant grade.
  EXPECT_NEAR(tt::road_level(p, 50) - tt::road_level(p, -50), 100 * p.grade, 1e-9);
}

TEST(TerrainsRoad, EmbankmentSlopeInCutAndFill) {
  for (double z_scale : {1.0, 0.1}) {
    auto p = local_road();
    p.z_scale = z_scale;
    const double half = 0.5 * p.width, h = 0.01, want = z_scale / p.side_slope;
    int cut = 0, fill = 0;
    for (double s = -100; s <= 100; s += 2.5)
      for (int side : {-1, 1}) {
        const double D = tt::embankment_offset(p, s, side);
        if (D - half < 1.0) continue;  // too narrow to probe in its interior
        for (double f : {0.25, 0.5, 0.75}) {
          const double d = half + f * (D - half);
          // Slope moving away from the road: up in cut, down in fill.
          const double slope = (z_sd(p, s, side * (d + h)) - z_sd(p, s, side * (d - h))) / (2 * h);
          if (tt::cut_depth(p, s, side) > 0) {
            EXPECT_NEAR(slope, want, 1e-6) << "cut s=" << s << " side=" << side;
            ++cut;
          } else {
            EXPECT_NEAR(slope, -want, 1e-6) << "fill s=" << s << " side=" << side;
            ++fill;
          }
        }
      }
    EXPECT_GT(cut, 30);
    EXPECT_GT(fill, 30);
  }
}

TEST(TerrainsRoad, RealCutAndFillOfAFewMetres) {
  const auto p = local_road();
  double max_cut = 0, max_fill = 0;
  bool side_hill = false;  // cut on one side and fill on the other at the same station
  for (double s = -110; s <= 110; s += 1)
    if (inside_local(p, s, 0)) {
      const double l = tt::cut_depth(p, s, -1), r = tt::cut_depth(p, s, 1);
      max_cut = std::max({max_cut, l, r});
      max_fill = std::max({max_fill, -l, -r});
      side_hill |= (l > 0.2 && r < -0.2) || (l < -0.2 && r > 0.2);
    }
  EXPECT_GT(max_cut, 2.5);
  EXPECT_LT(max_cut, 6.0);
  EXPECT_GT(max_fill, 2.5);
  EXPECT_LT(max_fill, 6.0);
  EXPECT_TRUE(side_hill);
}

TEST(TerrainsRoad, RoadIsObliqueToTheAxes) {
  const auto n = road_normal(local_road());
  EXPECT_GT(std::abs(n.nx), 0.1);
  EXPECT_GT(std::abs(n.ny), 0.1);
}

TEST(TerrainsRoad, HillIsFlatterThanTheEmbankments) {
  // The uniqueness of the embankment/hill intersection relies on it.
  const auto p = local_road();
  double worst = 0;
  const double h = 0.01;
  for (double x = 0; x <= p.size_x; x += 1)
    for (double y = 0; y <= p.size_y; y += 1) {
      const double gx = (tt::hill_height(p, x + h, y) - tt::hill_height(p, x - h, y)) / (2 * h);
      const double gy = (tt::hill_height(p, x, y + h) - tt::hill_height(p, x, y - h)) / (2 * h);
      worst = std::max(worst, std::hypot(gx, gy));
    }
  EXPECT_LT(worst, 0.25);
  EXPECT_GT(worst, 0.05);  // but it is a real rolling hillside, not a plane
}

TEST(TerrainsRoad, ContinuousEverywhere) {
  // Lipschitz bound on a fine grid: a jump anywhere would exceed the steepest slope (1/1.5) times the step.
  const auto p = local_road();
  const double step = 0.1;
  for (double x = 0; x < p.size_x; x += step * 7)
    for (double y = 0; y < p.size_y; y += step) {
      const double z = tt::road_height(p, x, y);
      ASSERT_LE(std::abs(tt::road_height(p, x + step, y) - z), step * 0.7) << x << " " << y;
      ASSERT_LE(std::abs(tt::road_height(p, x, y + step) - z), step * 0.7) << x << " " << y;
    }
}

TEST(TerrainsRoad, ContinuousAcrossEachCrease) {
  const auto p = local_road();
  const auto n = road_normal(p);
  const double eps = 1e-7;
  for (const auto& line : tt::road_crease_lines(p, 2.5))
    for (const Vec3& q : line.points) {
      const double a = tt::road_height(p, q.x - eps * n.nx, q.y - eps * n.ny);
      const double b = tt::road_height(p, q.x + eps * n.nx, q.y + eps * n.ny);
      EXPECT_LE(std::abs(a - b), 2e-7);
      EXPECT_LE(std::abs(a - q.z), 2e-7);
    }
}

TEST(TerrainsRoad, CreaseLinesAreOnTheCreases) {
  const auto p = local_road();
  const auto n = road_normal(p);
  const double half = 0.5 * p.width, h = 0.05;
  const auto lines = tt::road_crease_lines(p, 2.5);
  ASSERT_EQ(lines.size(), 4u);
  int kinks = 0;
  for (const auto& line : lines) {
    ASSERT_GT(line.points.size(), 80u);  // ~220 m of road at 2.5 m
    const bool edge = line.kind == tt::RoadCrease::LeftEdge || line.kind == tt::RoadCrease::RightEdge;
    for (std::size_t i = 0; i < line.points.size(); ++i) {
      const Vec3& q = line.points[i];
      EXPECT_NEAR(tt::distance_to_crease(p, q.x, q.y), 0.0, 1e-6);
      EXPECT_EQ(q.z, tt::road_height(p, q.x, q.y));
      EXPECT_TRUE(tt::contains(tt::extent(p), q.x, q.y));
      if (i > 0) {
        EXPECT_LE(std::hypot(q.x - line.points[i - 1].x, q.y - line.points[i - 1].y), 2.5 * 1.02);
      }
      const auto c = tt::road_coords(p, q.x, q.y);
      const int side = c.d > 0 ? 1 : -1;
      if (edge) {
        EXPECT_NEAR(std::abs(c.d), half, 1e-9);
      }
      // The slope along the normal changes at the crease (where there is an embankment to change to).
      const double width = tt::embankment_offset(p, c.s, side) - half;
      if (width < 0.3) continue;
      const double z0 = tt::road_height(p, q.x, q.y);
      const double in = (z0 - tt::road_height(p, q.x - side * h * n.nx, q.y - side * h * n.ny)) / h;
      const double out = (tt::road_height(p, q.x + side * h * n.nx, q.y + side * h * n.ny) - z0) / h;
      EXPECT_GT(std::abs(out - in), 0.3) << "kind " << static_cast<int>(line.kind) << " s=" << c.s;
      ++kinks;
    }
  }
  EXPECT_GT(kinks, 300);
}

TEST(TerrainsRoad, SmoothAwayFromCreases) {
  // If distance_to_crease missed a crease, one-sided slopes would disagree somewhere here.
  const auto p = local_road();
  tt::Rng rng(7);
  const double h = 0.05;
  int checked = 0;
  for (int i = 0; i < 20000; ++i) {
    const double x = rng.uniform(0, p.size_x), y = rng.uniform(0, p.size_y);
    if (tt::distance_to_crease(p, x, y) < 3 * h) continue;
    const double z = tt::road_height(p, x, y);
    for (auto [dx, dy] : {std::pair{1.0, 0.0}, std::pair{0.0, 1.0}}) {
      const double fwd = (tt::road_height(p, x + h * dx, y + h * dy) - z) / h;
      const double back = (z - tt::road_height(p, x - h * dx, y - h * dy)) / h;
      ASSERT_NEAR(fwd, back, 0.005) << x << " " << y;
    }
    ++checked;
  }
  EXPECT_GT(checked, 19000);
}

TEST(TerrainsRoad, DistanceToCreaseMatchesBruteForce) {
  const auto p = local_road();
  std::vector<Vec3> dense;
  for (const auto& line : tt::road_crease_lines(p, 0.05))
    dense.insert(dense.end(), line.points.begin(), line.points.end());
  tt::Rng rng(11);
  for (int i = 0; i < 300; ++i) {
    // Points within ~20 m of the road, where the distance matters.
    const double s = rng.uniform(-95, 95), d = rng.uniform(-20, 20);
    const Vec3 q = tt::road_point(p, s, d);
    double brute = std::numeric_limits<double>::infinity();
    for (const Vec3& c : dense) brute = std::min(brute, std::hypot(c.x - q.x, c.y - q.y));
    const double got = tt::distance_to_crease(p, q.x, q.y);
    EXPECT_GE(got, brute - 0.03) << "s=" << s << " d=" << d;  // 0.03: half the dense spacing, and some
    EXPECT_LE(got, brute * 1.02 + 0.03) << "s=" << s << " d=" << d;
  }
}

TEST(TerrainsRoad, WorldAndLocalOriginAgree) {
  const auto local = local_road();
  const tt::RoadParams world;  // UTM-like default origin
  tt::Rng rng(3);
  for (int i = 0; i < 1000; ++i) {
    const double x = rng.uniform(0, 200), y = rng.uniform(0, 200);
    EXPECT_NEAR(tt::road_height(world, world.origin_x + x, world.origin_y + y), tt::road_height(local, x, y), 1e-8);
  }
}

TEST(TerrainsRoad, GentleVariantIsScaledByAtenth) {
  const tt::RoadParams p;
  tt::RoadParams g = p;
  g.z_scale = 0.1;
  tt::Rng rng(5);
  for (int i = 0; i < 1000; ++i) {
    const double x = p.origin_x + rng.uniform(0, 200), y = p.origin_y + rng.uniform(0, 200);
    EXPECT_NEAR(tt::road_height(g, x, y), 0.1 * tt::road_height(p, x, y), 1e-12);
  }
}

TEST(TerrainsRoad, SampleIsDeterministic) {
  const tt::RoadParams p;
  const auto a = tt::sample_road(p, tt::kRoadSampling);
  const auto b = tt::sample_road(p, tt::kRoadSampling);
  EXPECT_EQ(a, b);
  auto other = tt::kRoadSampling;
  other.seed = 2;
  const auto c = tt::sample_road(p, other);
  EXPECT_NE(a, c);
  EXPECT_EQ(a.size(), c.size());  // only the random points differ
}

TEST(TerrainsRoad, SampleIsCompleteAndClean) {
  const tt::RoadParams p;
  const auto sp = tt::kRoadSampling;
  const auto pts = tt::sample_road(p, sp);
  EXPECT_GE(pts.size(), 4000u);
  EXPECT_LE(pts.size(), 6000u);
  const auto e = tt::extent(p);
  std::size_t on_crease = 0;
  for (const Vec3& q : pts) {
    ASSERT_TRUE(tt::contains(e, q.x, q.y)) << q.x << " " << q.y;
    ASSERT_EQ(q.z, tt::road_height(p, q.x, q.y));
    on_crease += tt::distance_to_crease(p, q.x, q.y) < 1e-6;
  }
  EXPECT_GE(min_xy_separation(pts), sp.min_separation);
  EXPECT_GT(on_crease, 0.95 * 4 * 220 / sp.crease_spacing);  // four lines across ~220 m of road
  // No point off the road edges lies within min_separation of them (no sliver strips).
  for (const Vec3& q : pts) {
    const double off_edge = std::abs(std::abs(tt::road_coords(p, q.x, q.y).d) - 0.5 * p.width);
    EXPECT_TRUE(off_edge < 1e-6 || off_edge >= sp.min_separation) << q.x << " " << q.y;
  }
  // Every crease point is in the sample, or dropped only for a kept point or road edge within min_separation.
  for (const auto& line : tt::road_crease_lines(p, sp.crease_spacing))
    for (const Vec3& c : line.points) {
      const bool covered =
          std::abs(std::abs(tt::road_coords(p, c.x, c.y).d) - 0.5 * p.width) < sp.min_separation ||
          std::any_of(pts.begin(), pts.end(),
                      [&](const Vec3& q) { return std::hypot(q.x - c.x, q.y - c.y) < sp.min_separation; });
      EXPECT_TRUE(covered) << c.x << " " << c.y;
    }
  // The four extent corners are there, so a TIN of the sample covers the whole extent.
  for (auto [x, y] : {std::pair{e.x0, e.y0}, std::pair{e.x1, e.y0}, std::pair{e.x1, e.y1}, std::pair{e.x0, e.y1}})
    EXPECT_TRUE(std::any_of(pts.begin(), pts.end(), [&](const Vec3& q) { return q.x == x && q.y == y; }));
}

// make_testdata --road 10000000 grows the extent 47-fold: the embankments then reach hundreds of metres
// from the centreline and cross the extent's edges far beyond its stations (a fixed scan margin failed).
TEST(TerrainsRoad, LargeExtentHasItsCreaseLines) {
  tt::RoadParams p = local_road();
  p.size_x *= 47.2;
  p.size_y *= 47.2;
  const auto e = tt::extent(p);
  auto on_edge = [&](const Vec3& q) { return q.x == e.x0 || q.x == e.x1 || q.y == e.y0 || q.y == e.y1; };
  const auto lines = tt::road_crease_lines(p, 100.0);
  ASSERT_EQ(lines.size(), 4u);
  for (const auto& line : lines) {
    ASSERT_GT(line.points.size(), 80u);  // > 9 km of road at 100 m
    EXPECT_TRUE(on_edge(line.points.front()));
    EXPECT_TRUE(on_edge(line.points.back()));
    for (const Vec3& q : line.points) {
      EXPECT_TRUE(tt::contains(e, q.x, q.y));
      EXPECT_NEAR(tt::distance_to_crease(p, q.x, q.y), 0.0, 1e-6);
    }
  }
  auto few = tt::kRoadSampling;
  few.n_random = 300;
  few.crease_spacing = 100.0;
  few.boundary_spacing = 100.0;
  const auto pts = tt::sample_road(p, few);
  EXPECT_GT(pts.size(), 300u + 4 * 80);
  for (const Vec3& q : pts) EXPECT_TRUE(tt::contains(e, q.x, q.y));
}

TEST(TerrainsRoad, RejectsBadParameters) {
  auto p = local_road();
  p.width = 0;
  EXPECT_THROW(tt::sample_road(p), std::invalid_argument);
  auto s = tt::kRoadSampling;
  s.min_separation = 0;
  EXPECT_THROW(tt::sample_road(local_road(), s), std::invalid_argument);
}

// ---------------------------------------------------------------------------------------------------

TEST(TerrainsRoof, HeightsAtKnownPlaces) {
  const auto p = local_roof();
  EXPECT_EQ(tt::roof_height(p, p.centre_x, p.centre_y), p.ground + p.height);
  EXPECT_EQ(tt::roof_height(p, 1, 1), p.ground);
  const auto corners = tt::roof_corners(p);
  ASSERT_EQ(corners.size(), 6u);
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(corners[i].z, p.ground, 1e-12);
  for (int i = 4; i < 6; ++i) EXPECT_NEAR(corners[i].z, p.ground + p.height, 1e-12);
  // Ridge length 2 (L - W) for an equal-pitch hip roof.
  EXPECT_NEAR(std::hypot(corners[4].x - corners[5].x, corners[4].y - corners[5].y), 2 * (p.half_length - p.half_width),
              1e-12);
}

TEST(TerrainsRoof, PiecewisePlanar) {
  // On each facet, second differences vanish and the gradient is one constant per facet.
  const auto p = local_roof();
  const double h = 0.5;
  tt::Rng rng(9);
  std::vector<std::vector<std::pair<double, double>>> grads(5);
  for (int i = 0; i < 20000; ++i) {
    const double x = rng.uniform(0, p.size_x), y = rng.uniform(0, p.size_y);
    if (tt::distance_to_crease(p, x, y) < 2 * h) continue;
    const auto f = tt::roof_facet(p, x, y);
    auto z = [&](double dx, double dy) { return tt::roof_height(p, x + dx, y + dy); };
    ASSERT_NEAR(z(h, 0) - 2 * z(0, 0) + z(-h, 0), 0.0, 1e-10);
    ASSERT_NEAR(z(0, h) - 2 * z(0, 0) + z(0, -h), 0.0, 1e-10);
    ASSERT_NEAR(z(h, h) - z(h, -h) - z(-h, h) + z(-h, -h), 0.0, 1e-10);
    grads[static_cast<int>(f)].push_back({(z(h, 0) - z(-h, 0)) / (2 * h), (z(0, h) - z(0, -h)) / (2 * h)});
  }
  for (const auto& g : grads) {
    ASSERT_GT(g.size(), 100u);  // every facet was hit
    for (const auto& v : g) {
      EXPECT_NEAR(v.first, g[0].first, 1e-9);
      EXPECT_NEAR(v.second, g[0].second, 1e-9);
    }
  }
  // The roof facets all have the same pitch, height / half_width.
  for (int f = 1; f < 5; ++f)
    EXPECT_NEAR(std::hypot(grads[f][0].first, grads[f][0].second), p.height / p.half_width, 1e-9);
  EXPECT_NEAR(std::hypot(grads[0][0].first, grads[0][0].second), 0.0, 1e-12);
}

TEST(TerrainsRoof, CreasePointsAreOnCreases) {
  const auto p = local_roof();
  const auto sp = tt::kRoofSampling;
  const auto pts = tt::sample_roof(p, sp);
  std::size_t on_crease = 0;
  for (const Vec3& q : pts) {
    if (tt::distance_to_crease(p, q.x, q.y) > 1e-9) continue;
    ++on_crease;
    const double h = 0.05;
    // A plane has opposite slopes in opposite directions; a crease breaks that symmetry.
    double asym = 0;
    for (int k = 0; k < 8; ++k) {
      const double a = k * std::numbers::pi / 8;
      const double g1 = (tt::roof_height(p, q.x + h * std::cos(a), q.y + h * std::sin(a)) - q.z) / h;
      const double g2 = (tt::roof_height(p, q.x - h * std::cos(a), q.y - h * std::sin(a)) - q.z) / h;
      asym = std::max(asym, std::abs(g1 + g2));
    }
    EXPECT_GT(asym, 0.1) << q.x << " " << q.y;
  }
  // Each crease (ridge, hips, eaves) split into equal steps <= crease_spacing, plus the 6 corners once each.
  std::size_t expected = tt::roof_corners(p).size();
  for (const auto& s : tt::roof_crease_segments(p))
    expected += static_cast<std::size_t>(std::ceil(std::hypot(s.b.x - s.a.x, s.b.y - s.a.y) / sp.crease_spacing)) - 1;
  EXPECT_EQ(on_crease, expected);
  // Each corner is sampled exactly once.
  for (const Vec3& c : tt::roof_corners(p))
    EXPECT_EQ(std::count_if(pts.begin(), pts.end(), [&](const Vec3& q) { return q.x == c.x && q.y == c.y; }), 1);
  // Creases are sampled more densely than the random points, so each facet's boundary is in the TIN's reach.
  const double random_spacing = std::sqrt(p.size_x * p.size_y / sp.n_random);
  EXPECT_LT(sp.crease_spacing, random_spacing);
}

TEST(TerrainsRoof, SampleIsDeterministicCleanAndInside) {
  const tt::RoofParams p;  // UTM-like origin
  const auto sp = tt::kRoofSampling;
  const auto a = tt::sample_roof(p, sp);
  EXPECT_EQ(a, tt::sample_roof(p, sp));
  auto other = sp;
  other.seed = 99;
  EXPECT_NE(a, tt::sample_roof(p, other));
  EXPECT_GE(a.size(), 1000u);
  EXPECT_LE(a.size(), 2000u);
  const auto e = tt::extent(p);
  for (const Vec3& q : a) {
    ASSERT_TRUE(tt::contains(e, q.x, q.y));
    ASSERT_EQ(q.z, tt::roof_height(p, q.x, q.y));
  }
  EXPECT_GE(min_xy_separation(a), sp.min_separation);
}

TEST(TerrainsRoof, CreaseSegmentsAreSampledDensely) {
  const auto p = local_roof();
  const auto sp = tt::kRoofSampling;
  const auto pts = tt::sample_roof(p, sp);
  const auto segs = tt::roof_crease_segments(p);
  ASSERT_EQ(segs.size(), 9u);  // ridge, 4 hips, 4 eaves
  for (const auto& s : segs) {
    EXPECT_NEAR(tt::distance_to_crease(p, 0.5 * (s.a.x + s.b.x), 0.5 * (s.a.y + s.b.y)), 0.0, 1e-12);
    // Sample points on this segment, ordered along it: consecutive gaps are at most the spacing.
    const double len = std::hypot(s.b.x - s.a.x, s.b.y - s.a.y);
    std::vector<double> t;
    for (const Vec3& q : pts) {
      const double u = ((q.x - s.a.x) * (s.b.x - s.a.x) + (q.y - s.a.y) * (s.b.y - s.a.y)) / (len * len);
      const double off = std::abs((q.x - s.a.x) * (s.b.y - s.a.y) - (q.y - s.a.y) * (s.b.x - s.a.x)) / len;
      if (off < 1e-9 && u > -1e-12 && u < 1 + 1e-12) t.push_back(u * len);
    }
    std::sort(t.begin(), t.end());
    ASSERT_GE(t.size(), 2u);
    EXPECT_NEAR(t.front(), 0.0, 1e-9);
    EXPECT_NEAR(t.back(), len, 1e-9);
    for (std::size_t i = 1; i < t.size(); ++i) EXPECT_LE(t[i] - t[i - 1], sp.crease_spacing + 1e-9);
  }
}

TEST(TerrainsRoof, SquarePyramidVariant) {
  auto p = local_roof();
  p.half_length = p.half_width = 25;
  const auto corners = tt::roof_corners(p);
  ASSERT_EQ(corners.size(), 5u);
  EXPECT_NEAR(corners[4].z, p.ground + p.height, 1e-12);
  EXPECT_EQ(tt::roof_crease_segments(p).size(), 8u);
  const auto pts = tt::sample_roof(p);
  EXPECT_GE(min_xy_separation(pts), tt::kRoofSampling.min_separation);
}

// ---------------------------------------------------------------------------------------------------
// Terraces

TEST(TerrainsTerraces, FlatTreadsSteepRisersAndCreasesBetween) {
  tt::TerraceParams p;
  p.origin_x = p.origin_y = 0;
  const double c = std::cos(p.angle_deg * std::numbers::pi / 180), s = std::sin(p.angle_deg * std::numbers::pi / 180);
  const double period = p.tread + p.riser;
  // The point at across-slope w and along-slope v.
  auto at = [&](double w, double v) { return std::pair{c * w - s * v, s * w + c * v}; };
  auto z = [&](double w, double v) {
    const auto [x, y] = at(w, v);
    return tt::terrace_height(p, x, y);
  };
  for (int k = 1; k < 5; ++k) {
    const double w0 = k * period;
    EXPECT_NEAR(z(w0 + 2, 30), z(w0 + p.tread - 2, 30), 1e-9) << "tread " << k << " is flat across";
    EXPECT_NEAR(z(w0 + p.tread + 1, 30) - z(w0 + p.tread, 30), p.rise / p.riser, 1e-9) << "riser slope";
    EXPECT_NEAR(z(w0, 30) - z(w0 - period, 30), p.rise, 1e-9) << "one step per period";
    EXPECT_NEAR(z(w0 + 2, 40) - z(w0 + 2, 30), 10 * p.grade, 1e-9) << "grade along the terraces";
    for (double f : {0.0, p.tread}) {
      const auto [x, y] = at(w0 + f, 30);
      EXPECT_NEAR(tt::distance_to_crease(p, x, y), 0, 1e-9);
      const double eps = 1e-6;  // continuous across the crease, with a kink
      EXPECT_NEAR(z(w0 + f - eps, 30), z(w0 + f + eps, 30), 1e-5);
    }
    const auto [x, y] = at(w0 + 3, 30);
    EXPECT_NEAR(tt::distance_to_crease(p, x, y), 3, 1e-9);
  }
}

TEST(TerrainsTown, EachCellIsItsOwnRoofWithoutTheBorderPoints) {
  const tt::RoofParams p;
  const auto town = tt::sample_town(p, 3);
  const tt::Extent e = tt::town_extent(p, 3);
  EXPECT_EQ(e.x1 - e.x0, 3 * p.size_x);
  // Nine roofs of the testdata sampling, each without the points on its cell's border (of which the
  // single roof has 4 corners and a ring every 10 m).
  const std::size_t one = tt::sample_roof(p).size();
  EXPECT_GT(town.size(), 9 * (one - 60));
  EXPECT_LT(town.size(), 9 * one);
  std::vector<std::vector<std::pair<double, double>>> local(9);  // each cell's points, in cell coordinates
  for (const Vec3& q : town) {
    const tt::RoofParams c = tt::town_cell(p, 3, q.x, q.y);
    const double x = q.x - c.origin_x, y = q.y - c.origin_y;
    ASSERT_GT(std::min({x, y, c.size_x - x, c.size_y - y}), 1e-6);
    ASSERT_EQ(q.z, tt::roof_height(c, q.x, q.y));
    local[static_cast<std::size_t>(std::lround((c.origin_x - p.origin_x) / p.size_x) * 3 +
                                   std::lround((c.origin_y - p.origin_y) / p.size_y))]
        .push_back({std::round(x * 1e6), std::round(y * 1e6)});
  }
  for (auto& cell : local) {
    EXPECT_GT(cell.size(), one - 60);
    std::sort(cell.begin(), cell.end());
  }
  EXPECT_NE(local[0], local[1]);  // each cell has its own seed: not the first cell shifted
  EXPECT_EQ(tt::town_cell(p, 3, p.origin_x - 50, p.origin_y + 1e6).origin_y, p.origin_y + 2 * p.size_y);  // clamped
}

// ---------------------------------------------------------------------------------------------------
// Lidar-like samplings

TEST(TerrainsLidar, PointsAreInsideInMillimetresWithTheTrueHeight) {
  const tt::RoadParams p;
  const tt::Extent e = tt::extent(p);
  const auto truth = [&](double x, double y) { return tt::road_height(p, x, y); };
  for (const auto pattern : {tt::LidarPattern::Random, tt::LidarPattern::Jittered}) {
    const auto pts = tt::sample_lidar(e, 4000, pattern, 3, truth);
    EXPECT_EQ(pts.size(), pattern == tt::LidarPattern::Random ? 4000u : 63u * 63u);
    for (const Vec3& q : pts) {
      ASSERT_TRUE(tt::contains(e, q.x, q.y));
      ASSERT_EQ(std::round(q.x * 1000) / 1000, q.x);
      ASSERT_EQ(q.z, truth(q.x, q.y));
    }
    EXPECT_EQ(tt::sample_lidar(e, 4000, pattern, 3, truth).front().x, pts.front().x);
    EXPECT_NE(tt::sample_lidar(e, 4000, pattern, 4, truth).front().x, pts.front().x);
  }
}

TEST(TerrainsLidar, NoPointOnTheCreasesAndNoGapAroundThem) {
  const tt::RoadParams p;
  const tt::Extent e = tt::extent(p);
  const auto pts = tt::sample_lidar(e, 20000, tt::LidarPattern::Random, 5,
                                    [&](double x, double y) { return tt::road_height(p, x, y); });
  std::size_t on = 0, near = 0;
  for (const Vec3& q : pts) {
    const double d = tt::distance_to_crease(p, q.x, q.y);
    on += d < 1e-3;
    near += d < 0.5;
  }
  // Four crease lines of about 200 m: a 1 m band holds about 800 m² of the 40 000, so 2 % of the points.
  EXPECT_LT(on, 20u);
  EXPECT_GT(near, 250u);
  EXPECT_LT(near, 600u);
}

TEST(TerrainsLidar, JitteredHasOnePointPerCell) {
  const tt::Extent e{0, 0, 100, 50};
  const auto pts = tt::sample_lidar(e, 200, tt::LidarPattern::Jittered, 1, [](double, double) { return 0.0; });
  ASSERT_EQ(pts.size(), 200u);  // 20 x 10 cells of 5 m
  std::vector<int> cells(200, 0);
  for (const Vec3& q : pts) ++cells[static_cast<std::size_t>(q.y / 5) * 20 + static_cast<std::size_t>(q.x / 5)];
  EXPECT_TRUE(std::all_of(cells.begin(), cells.end(), [](int n) { return n == 1; }));
}

// ---------------------------------------------------------------------------------------------------

std::vector<Vec3> read_xyz(const std::filesystem::path& path, std::string* first_line) {
  std::ifstream f(path);
  if (!f) ADD_FAILURE() << "cannot read " << path << " (regenerate: build/tools/make_testdata testdata)";
  std::vector<Vec3> out;
  std::string line;
  bool first = true;
  while (std::getline(f, line)) {
    if (first && first_line) *first_line = line;
    first = false;
    if (line.empty() || line[0] == '#') continue;
    Vec3 q;
    double* v[3] = {&q.x, &q.y, &q.z};
    const char* c = line.data();
    const char* end = line.data() + line.size();
    for (double* d : v) {
      while (c < end && *c == ' ') ++c;
      const auto r = std::from_chars(c, end, *d);
      if (r.ec != std::errc{}) ADD_FAILURE() << "bad line: " << line;
      c = r.ptr;
    }
    out.push_back(q);
  }
  return out;
}

void expect_same(const std::vector<Vec3>& file, const std::vector<Vec3>& gen) {
  ASSERT_EQ(file.size(), gen.size());
  // Tolerance only for another libm's last-ulp differences; on this platform the values are identical.
  for (std::size_t i = 0; i < file.size(); ++i) {
    ASSERT_NEAR(file[i].x, gen[i].x, 1e-9) << i;
    ASSERT_NEAR(file[i].y, gen[i].y, 1e-9) << i;
    ASSERT_NEAR(file[i].z, gen[i].z, 1e-9) << i;
  }
}

TEST(TerrainsTestdata, FilesMatchTheGenerator) {
  const std::filesystem::path dir = std::filesystem::path(TINOPT_SOURCE_DIR) / "testdata";
  std::string head;
  const auto road = read_xyz(dir / "road.xyz", &head);
  EXPECT_TRUE(head.starts_with("# ")) << head;
  EXPECT_NE(head.find("make_testdata"), std::string::npos);
  const tt::RoadParams rp;
  const auto road_gen = tt::sample_road(rp, tt::kRoadSampling);
  expect_same(road, road_gen);

  tt::RoadParams gp = rp;
  gp.z_scale = 0.1;
  auto gentle_gen = road_gen;
  for (Vec3& q : gentle_gen) q.z = tt::road_height(gp, q.x, q.y);
  expect_same(read_xyz(dir / "road_gentle.xyz", nullptr), gentle_gen);

  expect_same(read_xyz(dir / "roof.xyz", nullptr), tt::sample_roof(tt::RoofParams{}, tt::kRoofSampling));

  std::uintmax_t total = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) total += entry.file_size();
  EXPECT_LE(total, 1u << 20);
}

}  // namespace
