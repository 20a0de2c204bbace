#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "triangulate/delaunay.h"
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
  for (int j = 0; j <= 4; ++j)
    for (int i = 0; i <= 4; ++i) tin.vertices.push_back({double(i), double(j), 0});
  auto id = [](int i, int j) { return Index(j * 5 + i); };
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 4; ++i) {
      if (j == 1 && (i == 1 || i == 2)) continue;
      tin.triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      tin.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  build_neighbours(tin);
  Validation v = validate(tin, {.terrain = true, .require_single_boundary = false});
  EXPECT_TRUE(v.ok) << (v.problems.empty() ? "" : v.problems.front());
  EXPECT_EQ(v.boundary_loops, 2u);
  EXPECT_EQ(v.euler, 0);
  v = validate(tin);
  EXPECT_FALSE(v.ok);
  EXPECT_TRUE(mentions(v, "2 loops"));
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
