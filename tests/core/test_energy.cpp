#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <cstring>
#include <numbers>

#include "core/energy.h"
#include "core/tin_stats.h"
#include "core/reorder.h"
#include "mesh_fixtures.h"
#include "optimize/swap.h"

namespace tinopt {
namespace {

using std::numbers::pi;

constexpr double kGammas[] = {1.0, 2.0, 4.0, 3.3};
constexpr double kThetas[] = {0.01, 0.3, 1.0, 2.0, 3.0};

bool same_bits(const Vec3& a, const Vec3& b) { return std::memcmp(&a, &b, sizeof(Vec3)) == 0; }

void expect_rel_near(double actual, double expected, double rel) {
  EXPECT_NEAR(actual, expected, rel * std::fabs(expected)) << "expected " << expected;
}

// Two faces meeting at dihedral theta across an edge: n0 = +z, n1 tilted by theta about the y axis.
Vec3 tilted(double theta) { return {std::sin(theta), 0, std::cos(theta)}; }

TEST(EnergyEdge, CosineMatchesAnalyticValue) {
  for (double gamma : kGammas)
    for (double theta : kThetas)
      for (double l : {0.5, 1.0, 7.25}) {
        SCOPED_TRACE(testing::Message() << "gamma " << gamma << " theta " << theta << " l " << l);
        // 1 - cos theta written as 2 sin^2(theta/2) so the reference is accurate for small theta.
        const double expected = std::pow(l * 2 * std::pow(std::sin(theta / 2), 2), 1 / gamma);
        expect_rel_near(edge_energy(EnergyKind::Cosine, gamma, l, {0, 0, 1}, tilted(theta)), expected, 1e-12);
      }
}

TEST(EnergyEdge, AngleMatchesAnalyticValue) {
  for (double gamma : kGammas)
    for (double theta : kThetas)
      for (double l : {0.5, 1.0, 7.25}) {
        SCOPED_TRACE(testing::Message() << "gamma " << gamma << " theta " << theta << " l " << l);
        expect_rel_near(edge_energy(EnergyKind::Angle, gamma, l, {0, 0, 1}, tilted(theta)),
                        std::pow(l * theta, 1 / gamma), 1e-12);
      }
}

TEST(EnergyEdge, IsSymmetricInTheTwoNormals) {
  const Vec3 a{0.1, -0.3, 0.9486832980505138}, b = tilted(0.7);
  for (EnergyKind kind : {EnergyKind::Cosine, EnergyKind::Angle})
    for (double gamma : kGammas) EXPECT_EQ(edge_energy(kind, gamma, 2.0, a, b), edge_energy(kind, gamma, 2.0, b, a));
}

TEST(EnergyEdge, CoplanarRoundingNoiseGivesExactlyZero) {
  const Vec3 n0{0, 0, 1};
  // Normals of coplanar faces computed from different corners differ in the last bits only.
  const Vec3 noisy[] = {{1e-15, 0, 1}, {-2e-15, 1e-15, 1 - 1e-16}, {3e-16, -4e-16, 1 - 2.2e-16}};
  for (const Vec3& n1 : noisy)
    for (EnergyKind kind : {EnergyKind::Cosine, EnergyKind::Angle})
      for (double gamma : kGammas) {
        EXPECT_EQ(edge_energy(kind, gamma, 10.0, n0, n1), 0.0);
        EXPECT_EQ(edge_energy(kind, gamma, 10.0, n1, n0), 0.0);
      }
  // A real (if tiny) fold well above the snap threshold still counts.
  for (EnergyKind kind : {EnergyKind::Cosine, EnergyKind::Angle})
    for (double gamma : kGammas) EXPECT_GT(edge_energy(kind, gamma, 10.0, n0, tilted(1e-8)), 0.0);
}

TEST(EnergyNormal, RotationsGiveBitIdenticalNormals) {
  test::Rng rng(11);
  Tin tin;
  for (int k = 0; k < 300; ++k)
    tin.vertices.push_back({rng.uniform(-1e3, 1e3), rng.uniform(-1e3, 1e3), rng.uniform(-50, 50)});
  for (Index a = 0; a + 2 < static_cast<Index>(tin.vertices.size()); a += 3) {
    // Index order varies so that each rotation puts a different index first.
    const Index b = a + 2, c = a + 1;
    const Vec3 n = triangle_normal(tin, a, b, c);
    EXPECT_TRUE(same_bits(n, triangle_normal(tin, b, c, a)));
    EXPECT_TRUE(same_bits(n, triangle_normal(tin, c, a, b)));
    EXPECT_NEAR(norm(n), 1.0, 1e-14);
    const Vec3 ref = cross(tin.vertices[b] - tin.vertices[a], tin.vertices[c] - tin.vertices[a]);
    EXPECT_GT(dot(n, ref), 0.0);  // orientation kept: CCW corners give the right-hand normal
  }
}

TEST(EnergyNormal, DegenerateTrianglesHaveZeroNormal) {
  Tin tin;
  tin.vertices = {{0, 0, 0}, {2, 2, 2}, {1, 1, 1},                // exactly collinear in 3D
                  {0, 0, 0}, {1, 0, 0}, {0.5, 0.5e-4, 0},         // 2 area / longest^2 = 0.5e-4 < kSliver
                  {0, 0, 5}, {1, 0, 5}, {0.5, 2e-4, 5},           // 2e-4: thin but above kSliver
                  {3, 3, 3}, {3, 3, 3}, {4, 5, 6}};               // repeated corner
  const Vec3 zero{0, 0, 0};
  for (Index a : {0, 3, 9}) {
    EXPECT_TRUE(same_bits(triangle_normal(tin, a, a + 1, a + 2), zero)) << a;
    EXPECT_TRUE(same_bits(triangle_normal(tin, a + 1, a + 2, a), zero)) << a;
  }
  const Vec3 thin = triangle_normal(tin, 6, 7, 8);
  EXPECT_NEAR(norm(thin), 1.0, 1e-12);
  EXPECT_NEAR(thin.z, 1.0, 1e-12);
}

// A symmetric roof: ridge p-q (length 2) at z = 1, eaves r, s at z = 0, faces at 45 degrees: dihedral 90.
Tin roof(bool valley = false) {
  const double top = valley ? 0 : 1, low = valley ? 1 : 0;
  return test::make_tin({{-1, 1, low}, {0, 0, top}, {0, 2, top}, {1, 1, low}},  // r, p, q, s
                        {{0, 1, 2}, {3, 2, 1}});
}

TEST(EnergyTotal, RoofMatchesAnalyticValue) {
  const Tin tin = roof();
  // One interior edge of length 2 at 90 degrees; the four boundary edges count 0.
  for (double gamma : kGammas) {
    expect_rel_near(total_energy(tin, {EnergyKind::Cosine, gamma}), std::pow(2.0 * 1.0, 1 / gamma), 1e-14);
    expect_rel_near(total_energy(tin, {EnergyKind::Angle, gamma}), std::pow(2.0 * pi / 2, 1 / gamma), 1e-14);
  }
  // Curvature: each ridge end gets l b / 4 = pi / 4.
  expect_rel_near(total_energy(tin, {EnergyKind::Curvature, 1.0}), pi / 2, 1e-14);
  expect_rel_near(total_energy(roof(true), {EnergyKind::Curvature, 1.0}), pi / 2, 1e-14);
}

TEST(EnergyTotal, SingleTriangleHasNoEnergy) {
  const Tin tin = test::make_tin({{0, 0, 0}, {1, 0, 3}, {0, 1, -2}}, {{0, 1, 2}});
  for (EnergyKind kind : {EnergyKind::Cosine, EnergyKind::Angle, EnergyKind::Curvature})
    EXPECT_EQ(total_energy(tin, {kind, 2.0}), 0.0);
}

TEST(EnergyTotal, PlanarTinHasExactlyZeroEnergy) {
  // A tilted plane: the per-triangle normals differ only by rounding, which the snap must absorb.
  std::vector<Vec3> pts = test::random_points(400, 5);
  for (Vec3& p : pts) p.z = 0.37 * p.x - 0.21 * p.y + 12.5;
  const Tin tin = triangulate(pts).tin;
  for (EnergyKind kind : {EnergyKind::Cosine, EnergyKind::Angle, EnergyKind::Curvature})
    for (double gamma : kGammas) EXPECT_EQ(total_energy(tin, {kind, gamma}), 0.0);
}

TEST(EnergyTotal, MatchesIndependentReferenceOnRandomMeshes) {
  const Tin meshes[] = {test::random_terrain(300, 21), test::noisy_sphere(5, 0.1, 22)};
  for (const Tin& tin : meshes) {
    for (double gamma : {1.0, 2.5, 4.0}) {
      expect_rel_near(total_energy(tin, {EnergyKind::Cosine, gamma}),
                      test::ref_energy(tin, EnergyKind::Cosine, gamma), 1e-11);
      expect_rel_near(total_energy(tin, {EnergyKind::Angle, gamma}),
                      test::ref_energy(tin, EnergyKind::Angle, gamma), 1e-11);
    }
    expect_rel_near(total_energy(tin, {EnergyKind::Curvature, 1.0}),
                    test::ref_energy(tin, EnergyKind::Curvature, 1.0), 1e-11);
  }
}

TEST(EnergyTotal, DegenerateTriangleAddsNoEnergy) {
  // energy.h (kSliver): a degenerate triangle "adds no energy". Sliver 0-1-2 (2 area / l^2 = 1e-6) is
  // upward in XY and shares edge 0-1 with a proper triangle, so that edge must count 0.
  const Tin tin = test::make_tin({{0, 0, 0}, {1, 0, 0}, {0.5, 1e-6, 0}, {0.5, -1, 1}}, {{0, 1, 2}, {1, 0, 3}});
  ASSERT_TRUE(test::is_zero_vec(triangle_normal(tin, 0, 1, 2)));
  for (EnergyKind kind : {EnergyKind::Cosine, EnergyKind::Angle, EnergyKind::Curvature}) {
    SCOPED_TRACE(static_cast<int>(kind));
    // The optimiser's caches already follow the rule; the global functional must agree with them.
    Tin copy = tin;
    const OptMesh m = make_opt_mesh(copy, {kind, 2.0}, {});
    EXPECT_EQ(cached_energy(m), 0.0);
    EXPECT_EQ(total_energy(tin, {kind, 2.0}), 0.0);
  }
}

TEST(EnergyTable, HistogramCountsADegenerateTrianglesEdgeAsThePicturesDo) {
  // A sliver's zero normal gives its edge no energy, but the histogram counts the edge (at 60 degrees).
  const Tin tin = test::make_tin({{0, 0, 0}, {1, 0, 0}, {0.5, 1e-6, 0}, {0.5, -1, 1}}, {{0, 1, 2}, {1, 0, 3}});
  const EnergyTable t = energy_table(tin, 4.0);
  EXPECT_EQ(t.Fc, 0.0);
  EXPECT_EQ(t.Fa, 0.0);
  EXPECT_EQ(t.dihedral.interior_edges, 1u);
  test::expect_same_histogram(t.dihedral, dihedral_histogram(tin));
}

TEST(EnergyTable, FieldsEqualTotalEnergy) {
  const Tin tin = test::random_terrain(200, 31);
  for (double gamma : {1.0, 2.5, 4.0}) {
    const EnergyTable t = energy_table(tin, gamma);
    EXPECT_EQ(t.Fc_g1, total_energy(tin, {EnergyKind::Cosine, 1.0}));
    EXPECT_EQ(t.Fc, total_energy(tin, {EnergyKind::Cosine, gamma}));
    EXPECT_EQ(t.Fa_g1, total_energy(tin, {EnergyKind::Angle, 1.0}));
    EXPECT_EQ(t.Fa, total_energy(tin, {EnergyKind::Angle, gamma}));
    EXPECT_GT(t.Fc, 0.0);
  }
}

TEST(EnergyTable, SameBitsInAnyTriangleOrderAndInTheOptimisersNumbering) {
  // 120 k triangles: above the size that sums in two halves on two threads.
  const Tin tin = test::random_terrain(60000, 41);
  const EnergyTable want = energy_table(tin, 4.0);
  EXPECT_EQ(want.Fc, total_energy(tin, {EnergyKind::Cosine, 4.0}));
  // Its dihedral histogram is the pictures': the pass that sums the energies counts the angles too.
  test::expect_same_histogram(want.dihedral, dihedral_histogram(tin));
  EXPECT_GT(want.dihedral.interior_edges, 170'000u);
  EXPECT_GT(want.dihedral.max_deg, 0.0);

  // The triangles shuffled and each rotated: the same triangles, so the same bits.
  Tin shuffled = tin;
  std::mt19937_64 rng(3);
  std::shuffle(shuffled.triangles.begin(), shuffled.triangles.end(), rng);
  for (Triangle& t : shuffled.triangles) std::rotate(t.begin(), t.begin() + rng() % 3, t.end());
  build_neighbours(shuffled);
  test::expect_same_table(energy_table(shuffled, 4.0), want);
  EXPECT_EQ(total_energy(shuffled, {EnergyKind::Cosine, 4.0}), want.Fc);

  // The optimiser's Hilbert order renumbers the vertices too: with the old numbers the same bits.
  Tin hilbert = tin;
  const Reordering order = reorder_for_locality(hilbert);
  test::expect_same_table(energy_table(hilbert, 4.0, &order.old_vertex), want);
  // Each term has the old bits: without the old numbers many normals take another rotation and move in
  // their last bits (the exact sum usually hides that, but not always).
  std::size_t moved = 0;
  for (std::size_t i = 0; i < hilbert.triangles.size(); ++i) {
    const Triangle& h = hilbert.triangles[i];
    const Triangle& t = tin.triangles[order.old_triangle[i]];
    ASSERT_TRUE(same_bits(triangle_normal(hilbert, h[0], h[1], h[2], order.old_vertex), triangle_normal(tin, t[0], t[1], t[2])))
        << "triangle " << i;
    moved += !same_bits(triangle_normal(hilbert, h[0], h[1], h[2]), triangle_normal(tin, t[0], t[1], t[2]));
  }
  EXPECT_GT(moved, hilbert.triangles.size() / 100) << "the test would not notice normals that ignore the numbering";
}

TEST(EnergyCurvature, SignedDihedralIsPositiveOnRidgeNegativeInValley) {
  for (bool valley : {false, true}) {
    const Tin tin = roof(valley);
    const Vec3 nt = triangle_normal(tin, 0, 1, 2), nn = triangle_normal(tin, 3, 2, 1);
    // Edge p-q (p = 1) seen from face t; the far corner of the other face is s = 3, and vice versa.
    const double b = signed_dihedral(tin, nt, nn, 1, 3);
    EXPECT_NEAR(b, valley ? -pi / 2 : pi / 2, 1e-14);
    EXPECT_EQ(signed_dihedral(tin, nn, nt, 2, 0), b);  // the same edge from the other side
  }
}

TEST(EnergyCurvature, PyramidMatchesHandComputation) {
  // Square pyramid, base (+-1, +-1, 0), apex (0, 0, h = +-1): four slant edges of length sqrt 3 at a
  // dihedral of 60 degrees (normals (1,0,1), (0,1,1)), convex up, concave down.
  for (double h : {1.0, -1.0}) {
    const Tin tin = test::make_tin({{0, 0, h}, {1, -1, 0}, {1, 1, 0}, {-1, 1, 0}, {-1, -1, 0}},
                                   {{0, 1, 2}, {0, 2, 3}, {0, 3, 4}, {0, 4, 1}});
    const double lb = std::sqrt(3.0) * pi / 3;
    // apex: |4 lb / 4|; each base corner: |lb / 4|.
    expect_rel_near(total_energy(tin, {EnergyKind::Curvature, 1.0}), lb + 4 * lb / 4, 1e-13);
    const double b = signed_dihedral(tin, triangle_normal(tin, 0, 1, 2), triangle_normal(tin, 0, 2, 3), 0, 3);
    EXPECT_NEAR(b, h > 0 ? pi / 3 : -pi / 3, 1e-14);
  }
}

TEST(EnergyCurvature, SaddleCancelsAtTheCentreVertex) {
  // Centre c at the origin, rim alternately up and down: ridges and valleys of equal l b meet at c,
  // so |h_c| = 0 and only the rim vertices count (the absolute value is per vertex, not per edge).
  const Tin tin = test::make_tin({{0, 0, 0}, {1, 0, 1}, {0, 1, -1}, {-1, 0, 1}, {0, -1, -1}},
                                 {{0, 1, 2}, {0, 2, 3}, {0, 3, 4}, {0, 4, 1}});
  const double l = std::sqrt(2.0), b = std::acos(1.0 / 3.0);  // normals (-1,1,1) and (-1,-1,1)
  expect_rel_near(total_energy(tin, {EnergyKind::Curvature, 1.0}), 4 * (l * b / 4), 1e-13);
  for (double gamma : kGammas) {
    expect_rel_near(total_energy(tin, {EnergyKind::Cosine, gamma}), 4 * std::pow(l * 2.0 / 3.0, 1 / gamma), 1e-13);
    expect_rel_near(total_energy(tin, {EnergyKind::Angle, gamma}), 4 * std::pow(l * b, 1 / gamma), 1e-13);
  }
}

}  // namespace
}  // namespace tinopt
