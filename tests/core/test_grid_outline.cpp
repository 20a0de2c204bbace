// Tests of the outline of a grid's valid nodes (core/grid_outline.h): full grids, nodata holes, isolated
// pixels, parts touching at one pixel.
#include <gtest/gtest.h>

#include <algorithm>
#include <set>
#include <string>
#include <vector>

#include "core/grid_outline.h"

namespace {

using tinopt::GridOutline;
using tinopt::grid_outline;

// Rows of '#' (valid) and '.' (nodata), all of one length.
std::vector<char> grid(const std::vector<std::string>& rows) {
  std::vector<char> v;
  for (const std::string& r : rows)
    for (char ch : r) v.push_back(ch == '#');
  return v;
}

// Every ring is simple (no node twice, in any ring) and steps between grid neighbours.
void expect_simple_rings(const GridOutline& g, std::size_t w) {
  std::set<std::size_t> seen;
  for (const auto& ring : g.rings) {
    ASSERT_GE(ring.size(), 3u);
    for (std::size_t i = 0; i < ring.size(); ++i) {
      EXPECT_TRUE(seen.insert(ring[i]).second) << "node " << ring[i] << " in two places";
      const std::size_t a = ring[i], b = ring[(i + 1) % ring.size()];
      const long dc = static_cast<long>(a % w) - static_cast<long>(b % w), dr = static_cast<long>(a / w) - static_cast<long>(b / w);
      EXPECT_LE(std::max(std::labs(dc), std::labs(dr)), 1) << a << " -> " << b;
    }
  }
}

TEST(GridOutline, AFullGridIsOneRingThroughEveryBorderNode) {
  const GridOutline g = grid_outline(std::vector<char>(5 * 4, 1), 5, 4);
  EXPECT_EQ(g.triangles, 2u * 4 * 3);
  ASSERT_EQ(g.rings.size(), 1u);
  EXPECT_EQ(g.rings[0].size(), 2u * (5 + 4) - 4);
  EXPECT_EQ(g.rings[0].front(), 0u);  // starts at its lowest node
  EXPECT_TRUE(g.isolated.empty());
  EXPECT_EQ(g.pinch_triangles, 0u);
  expect_simple_rings(g, 5);
}

TEST(GridOutline, ANodataPixelIsAHoleOfItsFourNeighbours) {
  const GridOutline g = grid_outline(grid({"#####", "#####", "##.##", "#####", "#####"}), 5, 5);
  ASSERT_EQ(g.rings.size(), 2u);
  EXPECT_EQ(g.rings[0].size(), 16u);
  EXPECT_EQ(g.rings[1].size(), 4u);  // the diamond of the hole's side neighbours
  EXPECT_EQ(std::set<std::size_t>(g.rings[1].begin(), g.rings[1].end()), (std::set<std::size_t>{7, 11, 13, 17}));
  EXPECT_EQ(g.triangles, 2u * 16 - 4);  // the four cells at the hole keep one triangle each
  expect_simple_rings(g, 5);
}

TEST(GridOutline, SinglePixelsAndOnePixelLinesAreIsolated) {
  const GridOutline g = grid_outline(grid({"###..#", "###...", "###.##"}), 6, 3);
  ASSERT_EQ(g.rings.size(), 1u);
  EXPECT_EQ(g.isolated, (std::vector<std::size_t>{5, 16, 17}));
}

TEST(GridOutline, PartsTouchingAtOnePixelAreSeparated) {
  // The middle pixel of row 1 is the corner of two triangles that touch there only.
  const GridOutline g = grid_outline(grid({".##", ".#.", "##."}), 3, 3);
  EXPECT_EQ(g.pinch_triangles, 1u);
  EXPECT_EQ(g.triangles, 1u);
  ASSERT_EQ(g.rings.size(), 1u);
  EXPECT_EQ(g.isolated.size(), 2u);  // the dropped triangle's two other corners
  expect_simple_rings(g, 3);
}

TEST(GridOutline, ADiagonalStaircaseGivesSimpleRings) {
  const GridOutline g = grid_outline(grid({"##....", "###...", ".###..", "..###.", "...###", "....##"}), 6, 6);
  EXPECT_GT(g.triangles, 0u);
  expect_simple_rings(g, 6);
}

TEST(GridOutline, NothingToOutlineWithoutACellOfThreeValidNodes) {
  const GridOutline g = grid_outline(grid({"#.#", ".#.", "#.#"}), 3, 3);
  EXPECT_TRUE(g.rings.empty());
  EXPECT_EQ(g.isolated.size(), 5u);
  EXPECT_TRUE(grid_outline(std::vector<char>(4, 1), 4, 1).rings.empty());  // one row: no cell
}

}  // namespace
