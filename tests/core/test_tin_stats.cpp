// The dihedral histogram of the report's chart and of `tinopt stats`.
#include <gtest/gtest.h>

#include <algorithm>
#include <numbers>
#include <vector>

#include "core/energy.h"
#include "core/fork_join.h"
#include "core/tin_stats.h"
#include "mesh_fixtures.h"

namespace tinopt {
namespace {

// The histogram the straightforward way: every normal first, then each interior edge once.
DihedralHistogram by_table(const Tin& tin) {
  DihedralHistogram h;
  h.edges_deg = {0, 0.5, 1, 2, 5, 10, 20, 45, 90, 180};
  h.counts.assign(h.edges_deg.size() - 1, 0);
  const std::vector<Vec3> normals = triangle_normals(tin);
  for_each_interior_edge(tin, [&](Index t, Index, Index n) {
    ++h.interior_edges;
    const double deg = angle_from_gap2(normal_gap2(normals[t], normals[n])) * 180 / std::numbers::pi;
    h.flat += deg == 0;
    h.max_deg = std::max(h.max_deg, deg);
    const auto k = static_cast<std::size_t>(std::upper_bound(h.edges_deg.begin(), h.edges_deg.end(), deg) - h.edges_deg.begin() - 1);
    h.counts[std::min(k, h.counts.size() - 1)]++;
  });
  return h;
}

void expect_same(const DihedralHistogram& a, const DihedralHistogram& b) {
  EXPECT_EQ(a.edges_deg, b.edges_deg);
  EXPECT_EQ(a.counts, b.counts);
  EXPECT_EQ(a.interior_edges, b.interior_edges);
  EXPECT_EQ(a.flat, b.flat);
  EXPECT_EQ(a.max_deg, b.max_deg);  // to the bit
}

// Normals computed where an edge needs them and two halves of the triangles counted apart give the
// histogram of the normals table, on a TIN large enough to split and on a small one that does not.
TEST(DihedralHistogram, IsTheNormalTablesOnOneAndOnTwoThreads) {
  const Tin road = test::road_tin(), large = test::random_terrain(60'000, 7);
  ASSERT_FALSE(worth_two_threads(road.triangles.size()));
  ASSERT_TRUE(worth_two_threads(large.triangles.size()));
  for (const Tin* tin : {&road, &large}) {
    const DihedralHistogram h = dihedral_histogram(*tin);
    expect_same(h, by_table(*tin));
    std::size_t binned = 0;
    for (std::size_t c : h.counts) binned += c;
    EXPECT_EQ(binned, h.interior_edges);
    EXPECT_EQ(h.interior_edges, compute_stats(*tin).interior_edges);
    EXPECT_GT(h.max_deg, 1.0);
  }
}

}  // namespace
}  // namespace tinopt
