#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "triangulate/delaunay.h"
#include "mesh_fixtures.h"
#include "test_util.h"
#include "core/validate.h"

namespace tinopt {
namespace {

bool mentions(const Validation& v, const std::string& what) {
  for (const std::string& p : v.problems)
    if (p.find(what) != std::string::npos) return true;
  return false;
}

Tin delaunay(std::size_t n, std::uint64_t seed) { return triangulate(test::random_points(n, seed)).tin; }

TEST(Validate, DelaunayTinIsValid) {
  const Tin tin = delaunay(500, 1);
  const Validation v = validate(tin);
  EXPECT_TRUE(v.ok) << (v.problems.empty() ? "" : v.problems.front());
  EXPECT_EQ(v.boundary_loops, 1u);
  EXPECT_EQ(v.components, 1u);
  EXPECT_EQ(v.euler, 1);
  EXPECT_EQ(v.unused_vertices, 0u);
}

TEST(Validate, CatchesADownwardTriangle) {
  Tin tin = delaunay(200, 2);
  // Drag an interior vertex far across its neighbours: some of its triangles fold over.
  std::size_t centre = 0;
  for (std::size_t i = 0; i < tin.vertices.size(); ++i)
    if (std::hypot(tin.vertices[i].x - 50, tin.vertices[i].y - 50) <
        std::hypot(tin.vertices[centre].x - 50, tin.vertices[centre].y - 50))
      centre = i;
  tin.vertices[centre].x += 1000;
  const Validation v = validate(tin);
  EXPECT_FALSE(v.ok);
  EXPECT_TRUE(mentions(v, "faces down"));
}

TEST(Validate, CatchesAsymmetricNeighbours) {
  Tin tin = delaunay(100, 3);
  for (auto& nb : tin.neighbours)
    if (nb[0] != kNone) {
      nb[0] = kNone;  // one side forgets its neighbour
      break;
    }
  const Validation v = validate(tin);
  EXPECT_FALSE(v.ok);
  EXPECT_TRUE(mentions(v, "not the other way round"));
}

TEST(Validate, CatchesANonManifoldEdge) {
  Tin tin;
  tin.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}, {0.2, 0.2, 1}};
  tin.triangles = {{0, 1, 2}, {1, 3, 2}, {1, 4, 2}};  // edge 1-2 in three triangles
  tin.neighbours = {{1, kNone, kNone}, {kNone, 0, kNone}, {kNone, kNone, kNone}};
  const Validation v = validate(tin);
  EXPECT_FALSE(v.ok);
  EXPECT_TRUE(mentions(v, "same direction"));
}

TEST(Validate, CatchesAVertexWrappedTwice) {
  // Seven triangles around the origin whose outer corners step by 4*pi/7: every triangle is
  // counter-clockwise and the fan is closed, yet it covers the plane twice.
  Tin tin;
  tin.vertices.push_back({0, 0, 0});
  for (int k = 0; k < 7; ++k) {
    const double a = k * 4 * std::numbers::pi / 7;
    tin.vertices.push_back({std::cos(a), std::sin(a), 0});
  }
  for (Index k = 0; k < 7; ++k) {
    tin.triangles.push_back({0, 1 + k, 1 + (k + 1) % 7});
    tin.neighbours.push_back({kNone, (k + 1) % 7, (k + 6) % 7});
  }
  const Validation v = validate(tin);
  EXPECT_FALSE(v.ok);
  EXPECT_TRUE(mentions(v, "wrapped 2 times")) << (v.problems.empty() ? "" : v.problems.front());
}

TEST(Validate, CountsBoundaryLoopsOfATinWithAHole) {
  // A 4x4 grid of squares with two inner cells removed: one outer loop, one hole.
  Tin tin;
  test::add_grid(tin, 0, 0, 4, 1, [](int i, int j) { return j == 1 && (i == 1 || i == 2); });
  build_neighbours(tin);
  Validation v = validate(tin);
  EXPECT_TRUE(v.ok) << (v.problems.empty() ? "" : v.problems.front());
  EXPECT_EQ(v.boundary_loops, 2u);
  EXPECT_EQ(v.components, 1u);
  EXPECT_EQ(v.holes, 1u);
  EXPECT_EQ(v.euler, 0);
  v = validate(tin, {.require_single_boundary = true});
  EXPECT_FALSE(v.ok);
  EXPECT_TRUE(mentions(v, "2 loops"));
}

// Coordinates far from the origin, as real data are: the checks must be exact there too.
constexpr double kX0 = 512345.25, kY0 = 5401234.75;

TEST(Validate, TwoComponentsApartAreValid) {
  Tin tin;
  test::add_grid(tin, kX0, kY0, 3, 2.5);
  test::add_grid(tin, kX0 + 20, kY0 + 3, 2, 2.5);
  build_neighbours(tin);
  const Validation v = validate(tin);
  EXPECT_TRUE(v.ok) << (v.problems.empty() ? "" : v.problems.front());
  EXPECT_EQ(v.components, 2u);
  EXPECT_EQ(v.boundary_loops, 2u);
  EXPECT_EQ(v.holes, 0u);
  EXPECT_EQ(v.euler, 2);
}

TEST(Validate, AnIslandInALakeIsValid) {
  // A 6x6 grid whose middle 4x4 cells are a lake, with a 2x2 island inside it that touches no shore.
  Tin tin;
  test::add_grid(tin, kX0, kY0, 6, 1, [](int i, int j) { return i >= 1 && i <= 4 && j >= 1 && j <= 4; });
  test::drop_unused_vertices(tin);
  test::add_grid(tin, kX0 + 2, kY0 + 2, 2, 0.5);
  build_neighbours(tin);
  const Validation v = validate(tin);
  EXPECT_TRUE(v.ok) << (v.problems.empty() ? "" : v.problems.front());
  EXPECT_EQ(v.components, 2u);
  EXPECT_EQ(v.boundary_loops, 3u);
  EXPECT_EQ(v.holes, 1u);
  EXPECT_EQ(v.unused_vertices, 0u);
}

TEST(Validate, CatchesComponentsThatOverlapInPlan) {
  // Each component alone is valid and their loops are consistent, so only a plan-view test sees this.
  Tin tin;
  test::add_grid(tin, kX0, kY0, 4, 1);
  test::add_grid(tin, kX0 + 2.5, kY0 + 1.5, 4, 1);
  build_neighbours(tin);
  const Validation v = validate(tin);
  EXPECT_FALSE(v.ok);
  EXPECT_TRUE(mentions(v, "cross or touch")) << (v.problems.empty() ? "" : v.problems.front());
}

TEST(Validate, CatchesAComponentLyingOnAnother) {
  // No boundary edges cross: the small grid lies wholly on the large one, where the loops wind twice.
  Tin tin;
  test::add_grid(tin, kX0, kY0, 6, 1);
  test::add_grid(tin, kX0 + 2.25, kY0 + 2.25, 2, 0.5);
  build_neighbours(tin);
  const Validation v = validate(tin);
  EXPECT_FALSE(v.ok);
  EXPECT_TRUE(mentions(v, "winds 2 times")) << (v.problems.empty() ? "" : v.problems.front());
}

TEST(Validate, CatchesComponentsTouchingAtOnePoint) {
  // Two grids whose corners meet at the same XY through two different vertices: not vertex-manifold in plan.
  Tin tin;
  test::add_grid(tin, kX0, kY0, 2, 1);
  test::add_grid(tin, kX0 + 2, kY0 + 2, 2, 1);
  build_neighbours(tin);
  const Validation v = validate(tin);
  EXPECT_FALSE(v.ok);
  EXPECT_TRUE(mentions(v, "cross or touch"));
}

TEST(Validate, CatchesUnusedVerticesAndBadIndices) {
  Tin tin = delaunay(50, 4);
  tin.vertices.push_back({-5, -5, 0});
  Validation v = validate(tin);
  EXPECT_FALSE(v.ok);
  EXPECT_EQ(v.unused_vertices, 1u);
  tin.triangles[0][0] = 9999;
  v = validate(tin);
  EXPECT_FALSE(v.ok);
  EXPECT_TRUE(mentions(v, "refers to vertex 9999"));
}

TEST(Validate, GeneralClosedMeshHasEulerTwo) {
  // A tetrahedron, consistently oriented outward.
  Tin tin;
  tin.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  tin.triangles = {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {0, 3, 2}};
  build_neighbours(tin);
  const Validation v = validate(tin, {.terrain = false, .require_single_boundary = false});
  EXPECT_TRUE(v.ok) << (v.problems.empty() ? "" : v.problems.front());
  EXPECT_EQ(v.euler, 2);
  EXPECT_EQ(v.boundary_loops, 0u);
  // As a terrain it fails: some faces point down.
  EXPECT_FALSE(validate(tin, {.terrain = true, .require_single_boundary = false}).ok);
}

}  // namespace
}  // namespace tinopt
