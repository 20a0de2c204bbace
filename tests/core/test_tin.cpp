#include <gtest/gtest.h>

#include "core/error.h"
#include "core/tin.h"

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

}  // namespace
}  // namespace tinopt
