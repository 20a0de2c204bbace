#include <gtest/gtest.h>

#include <algorithm>

#include "core/error.h"
#include "core/fork_join.h"
#include "core/tin.h"
#include "mesh_fixtures.h"
#include "test_util.h"

namespace tinopt {
namespace {

// Unit square split along its diagonal 0-2.
Tin square() {
  Tin t;
  t.vertices = {{0, 0, 0}, {1, 0, 0}, {1, 1, 1}, {0, 1, 0}};
  t.triangles = {{0, 1, 2}, {0, 2, 3}};
  return t;
}

TEST(Tin, BuildNeighboursFindsTheSharedEdge) {
  Tin t = square();
  build_neighbours(t);
  // Edge 1 of triangle 0 (opposite vertex 1) is 2-0; edge 2 of triangle 1 (opposite 3) is 0-2.
  EXPECT_EQ(t.neighbours[0], (Triangle{kNone, 1, kNone}));
  EXPECT_EQ(t.neighbours[1], (Triangle{kNone, kNone, 0}));
}

TEST(Tin, BuildNeighboursRejectsAThirdTriangleOnAnEdge) {
  Tin t = square();
  t.vertices.push_back({2, 2, 0});
  t.triangles.push_back({2, 0, 4});  // a third triangle on edge 0-2
  EXPECT_THROW(build_neighbours(t), Error);
}

TEST(Tin, BuildNeighboursRejectsInconsistentOrientation) {
  Tin t = square();
  t.triangles[1] = {0, 3, 2};  // clockwise: uses 2->0 like triangle 0
  try {
    build_neighbours(t, "mesh.ply");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("mesh.ply"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("same direction"), std::string::npos);
  }
}

TEST(Tin, BuildNeighboursRejectsBadIndicesAndRepeatedCorners) {
  Tin t = square();
  t.triangles[1] = {0, 2, 7};
  EXPECT_THROW(build_neighbours(t), Error);
  t.triangles[1] = {0, 2, 2};
  EXPECT_THROW(build_neighbours(t), Error);
}

// A TIN large enough for two halves: the neighbours of CGAL's own table, and the one-thread loop's first
// error, whichever half holds it.
TEST(Tin, BuildNeighboursOnTwoHalvesIsTheTriangulationsTableAndNamesTheFirstError) {
  Tin tin = test::random_terrain(60'000, 7);
  const std::size_t nt = tin.triangles.size();
  ASSERT_TRUE(worth_two_threads(nt));
  const std::vector<Triangle> table = tin.neighbours;
  tin.neighbours.clear();
  build_neighbours(tin);
  EXPECT_EQ(tin.neighbours, table);
  // A repeated corner shows at the triangle itself when its neighbours all come later (before it, the
  // neighbour that now shares an edge direction with it would report that first).
  auto before_its_neighbours = [&](std::size_t from) {
    for (std::size_t t = from; t < nt; ++t)
      if (std::all_of(table[t].begin(), table[t].end(), [&](Index n) { return n == kNone || n > static_cast<Index>(t); }))
        return t;
    return nt;
  };
  const std::size_t early = before_its_neighbours(0), late = before_its_neighbours(nt / 2 + 1);
  ASSERT_LT(early, nt / 2);
  ASSERT_LT(late, nt);
  tin.triangles[late][1] = tin.triangles[late][0];
  EXPECT_EQ(test::error_of([&] { build_neighbours(tin, "big.ply"); }),
            "big.ply: triangle " + std::to_string(late) + " repeats a vertex");
  tin.triangles[early][2] = tin.triangles[early][0];
  EXPECT_EQ(test::error_of([&] { build_neighbours(tin, "big.ply"); }),
            "big.ply: triangle " + std::to_string(early) + " repeats a vertex");
}

}  // namespace
}  // namespace tinopt
