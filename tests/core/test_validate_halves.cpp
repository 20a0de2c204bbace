// validate() on two threads: a TIN of kTwoThreadItems triangles or more is checked in halves, and the
// result must be the one-thread result, field by field, with defects planted where the second half looks.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "core/fork_join.h"
#include "core/validate.h"
#include "mesh_fixtures.h"

namespace tinopt {
namespace {

constexpr int kCells = 230;  // 2 x 230^2 = 105 800 triangles: above kTwoThreadItems, so the passes split

Index grid_id(int i, int j) { return static_cast<Index>(j * (kCells + 1) + i); }

Tin big_grid() {
  Tin tin;
  test::add_grid(tin, 0, 0, kCells, 1.0);
  build_neighbours(tin, "grid");
  return tin;
}

bool mentions(const Validation& v, const std::string& what) {
  for (const std::string& p : v.problems)
    if (p.find(what) != std::string::npos) return true;
  return false;
}

// Both thread counts, compared field by field; returns the two-thread result.
Validation same_on_one_and_two_threads(const Tin& tin) {
  EXPECT_TRUE(worth_two_threads(tin.triangles.size()));
  const Validation one = validate(tin, {.terrain = true, .require_single_boundary = false, .threads = 1});
  const Validation two = validate(tin, {.terrain = true, .require_single_boundary = false, .threads = 2});
  EXPECT_EQ(one.ok, two.ok);
  EXPECT_EQ(one.problems, two.problems);
  EXPECT_EQ(one.problem_count, two.problem_count);
  EXPECT_EQ(one.boundary_edges, two.boundary_edges);
  EXPECT_EQ(one.boundary_loops, two.boundary_loops);
  EXPECT_EQ(one.components, two.components);
  EXPECT_EQ(one.holes, two.holes);
  EXPECT_EQ(one.unused_vertices, two.unused_vertices);
  EXPECT_EQ(one.euler, two.euler);
  return two;
}

TEST(ValidateHalves, CleanGridIsValid) {
  const Validation v = same_on_one_and_two_threads(big_grid());
  EXPECT_TRUE(v.ok) << (v.problems.empty() ? "" : v.problems.front());
  EXPECT_EQ(v.boundary_edges, 4u * kCells);
  EXPECT_EQ(v.boundary_loops, 1u);
  EXPECT_EQ(v.euler, 1);
}

TEST(ValidateHalves, RepeatedAndBadIndicesInTheSecondHalf) {
  Tin tin = big_grid();
  const std::size_t nt = tin.triangles.size();
  tin.triangles[nt / 2 + 10][1] = tin.triangles[nt / 2 + 10][0];
  tin.triangles[nt - 5][2] = 999999;
  Validation v = same_on_one_and_two_threads(tin);
  EXPECT_FALSE(v.ok);
  ASSERT_EQ(v.problems.size(), 2u);
  EXPECT_EQ(v.problems[0], "triangle " + std::to_string(nt / 2 + 10) + " repeats a vertex");
  EXPECT_TRUE(mentions(v, "refers to vertex 999999"));
  // A bad index in the first half stops the check there: the second half's findings must not count.
  tin.triangles[100][0] = -7;
  v = same_on_one_and_two_threads(tin);
  EXPECT_EQ(v.problem_count, 1u);
  EXPECT_TRUE(mentions(v, "triangle 100 refers to vertex -7"));
}

TEST(ValidateHalves, NeighbourDefectsInBothHalvesInOrder) {
  Tin tin = big_grid();
  const std::size_t nt = tin.triangles.size();
  for (const std::size_t t : {std::size_t{500}, nt / 2 + 500, nt - 300})
    for (Index& n : tin.neighbours[t])
      if (n != kNone) {
        n = kNone;  // this side forgets its neighbour, which still names it
        break;
      }
  const Validation v = same_on_one_and_two_threads(tin);
  EXPECT_FALSE(v.ok);
  EXPECT_TRUE(mentions(v, "not the other way round"));
  EXPECT_TRUE(mentions(v, "is marked boundary but another triangle shares it"));
  EXPECT_TRUE(mentions(v, "triangle " + std::to_string(nt - 300)));
  EXPECT_EQ(v.problem_count, 6u);  // each forgotten side: once as asymmetric, once as a false boundary

  // The false boundaries are listed in triangle order, also when the vertex numbers run against the
  // triangles' (the edges are grouped by vertex, one half of the vertices at a time).
  Tin reversed = tin;
  const auto nv = static_cast<Index>(tin.vertices.size());
  std::reverse(reversed.vertices.begin(), reversed.vertices.end());
  for (Triangle& t : reversed.triangles)
    for (Index& c : t) c = nv - 1 - c;
  for (const Tin* which : {&tin, &reversed}) {
    const Validation w = same_on_one_and_two_threads(*which);
    std::vector<std::string> false_boundaries;
    for (const std::string& p : w.problems)
      if (p.find("is marked boundary") != std::string::npos) false_boundaries.push_back(p.substr(p.find(" of triangle ")));
    EXPECT_EQ(false_boundaries, (std::vector<std::string>{" of triangle 500 is marked boundary but another triangle shares it",
                                                          " of triangle " + std::to_string(nt / 2 + 500) +
                                                              " is marked boundary but another triangle shares it",
                                                          " of triangle " + std::to_string(nt - 300) +
                                                              " is marked boundary but another triangle shares it"}));
  }
}

TEST(ValidateHalves, SameDirectionEdgeInTheSecondHalf) {
  Tin tin = big_grid();
  Triangle& t = tin.triangles[tin.triangles.size() - 1000];
  std::swap(t[1], t[2]);  // reversed: its edges now run the same way as its neighbours'
  const Validation v = same_on_one_and_two_threads(tin);
  EXPECT_FALSE(v.ok);
  EXPECT_TRUE(mentions(v, "used twice in the same direction"));
  EXPECT_TRUE(mentions(v, "faces down"));
}

TEST(ValidateHalves, DownwardAndFlatTrianglesInBothHalves) {
  Tin tin = big_grid();
  // A first-half vertex moved onto its cell's diagonal makes one triangle flat; a second-half vertex
  // dragged across its neighbours folds its fan over.
  tin.vertices[grid_id(20, 10)] = {19.5, 10.5, 0};
  tin.vertices[grid_id(100, 200)].x += 3.5;
  const Validation v = same_on_one_and_two_threads(tin);
  EXPECT_FALSE(v.ok);
  EXPECT_TRUE(mentions(v, "is degenerate (zero area in XY)"));
  EXPECT_TRUE(mentions(v, "faces down"));
  EXPECT_TRUE(mentions(v, "triangles face down in all"));
}

TEST(ValidateHalves, BowtieVerticesInBothHalvesListedByVertex) {
  // Two cells taken out beside each other's corner leave that corner on two fans that touch only there.
  Tin tin;
  test::add_grid(tin, 0, 0, kCells, 1.0, [](int i, int j) {
    return (i == 181 && j == 180) || (i == 180 && j == 181) || (i == 31 && j == 20) || (i == 30 && j == 21);
  });
  build_neighbours(tin, "grid");
  const Validation v = same_on_one_and_two_threads(tin);
  EXPECT_FALSE(v.ok);
  ASSERT_EQ(v.problem_count, 2u);
  EXPECT_EQ(v.problems[0], "vertex " + std::to_string(grid_id(31, 21)) + " lies on 2 boundary fans (not vertex-manifold)");
  EXPECT_EQ(v.problems[1], "vertex " + std::to_string(grid_id(181, 181)) + " lies on 2 boundary fans (not vertex-manifold)");
}

TEST(ValidateHalves, UnusedVertexAndOverlappingComponentAtTheEnd) {
  Tin tin = big_grid();
  tin.vertices.push_back({-5, -5, 0});
  Validation v = same_on_one_and_two_threads(tin);
  EXPECT_FALSE(v.ok);
  EXPECT_EQ(v.unused_vertices, 1u);
  tin.vertices.pop_back();
  // A small grid lying on the big one: its triangles and vertices come last, in the second halves.
  test::add_grid(tin, 150.5, 170.25, 3, 1.0);
  build_neighbours(tin, "grid");
  v = same_on_one_and_two_threads(tin);
  EXPECT_FALSE(v.ok);
  EXPECT_EQ(v.components, 2u);
  EXPECT_TRUE(mentions(v, "overlap in plan"));
}

}  // namespace
}  // namespace tinopt
