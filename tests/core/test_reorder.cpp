#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <random>
#include <tuple>

#include "mesh_fixtures.h"
#include "core/reorder.h"
#include "core/validate.h"

namespace tinopt {
namespace {

struct Box {
  double xl = std::numeric_limits<double>::infinity(), yl = xl, xh = -xl, yh = -xl;
};
Box box_of(const Tin& tin) {
  Box b;
  for (const Vec3& v : tin.vertices) b.xl = std::min(b.xl, v.x), b.yl = std::min(b.yl, v.y), b.xh = std::max(b.xh, v.x), b.yh = std::max(b.yh, v.y);
  return b;
}

// The order must be (Hilbert key, old index) ascending: a plain sort of the pairs, which the radix sort
// in reorder.cpp replaces.
void check_order(const Tin& in, std::size_t n_random_for_message) {
  Tin tin = in;
  const Box b = box_of(in);
  const Reordering r = reorder_for_locality(tin);
  EXPECT_TRUE(validate(tin).ok);
  ASSERT_EQ(r.old_vertex.size(), in.vertices.size());
  ASSERT_EQ(r.old_triangle.size(), in.triangles.size());
  auto vkey = [&](Index v) { return hilbert_key(in.vertices[v].x, in.vertices[v].y, b.xl, b.yl, b.xh, b.yh); };
  auto tkey = [&](Index t) {
    const Vec3 &p = in.vertices[in.triangles[t][0]], &q = in.vertices[in.triangles[t][1]], &s = in.vertices[in.triangles[t][2]];
    return hilbert_key((p.x + q.x + s.x) / 3, (p.y + q.y + s.y) / 3, b.xl, b.yl, b.xh, b.yh);
  };
  for (std::size_t i = 1; i < r.old_vertex.size(); ++i)
    ASSERT_LT(std::make_tuple(vkey(r.old_vertex[i - 1]), r.old_vertex[i - 1]), std::make_tuple(vkey(r.old_vertex[i]), r.old_vertex[i]))
        << "vertex " << i << " of " << n_random_for_message;
  for (std::size_t i = 1; i < r.old_triangle.size(); ++i)
    ASSERT_LT(std::make_tuple(tkey(r.old_triangle[i - 1]), r.old_triangle[i - 1]),
              std::make_tuple(tkey(r.old_triangle[i]), r.old_triangle[i]))
        << "triangle " << i;
  for (std::size_t i = 0; i < r.old_vertex.size(); ++i) ASSERT_EQ(tin.vertices[i].z, in.vertices[r.old_vertex[i]].z);

  restore_order(tin, r);  // and back, to the bit
  EXPECT_TRUE(tin.vertices == in.vertices);
  EXPECT_TRUE(tin.triangles == in.triangles);
  EXPECT_TRUE(tin.neighbours == in.neighbours);
}

// The curve as it was computed before the table-driven walk (one rotate-and-flip step per level): the
// keys, and so the optimiser's visiting order and results, must not change.
std::uint32_t reference_hilbert_key(double x, double y, double x_lo, double y_lo, double x_hi, double y_hi) {
  constexpr std::uint32_t side = 1u << 16;
  auto cell = [](double v, double lo, double hi) {
    const double f = hi > lo ? (v - lo) / (hi - lo) : 0.0;
    return static_cast<std::uint32_t>(std::clamp(f, 0.0, 1.0) * (side - 1));
  };
  std::uint32_t cx = cell(x, x_lo, x_hi), cy = cell(y, y_lo, y_hi), key = 0;
  for (std::uint32_t s = side / 2; s > 0; s /= 2) {
    const std::uint32_t rx = (cx & s) ? 1 : 0, ry = (cy & s) ? 1 : 0;
    key += s * s * ((3 * rx) ^ ry);
    if (ry == 0) {
      if (rx == 1) cx = side - 1 - cx, cy = side - 1 - cy;
      std::swap(cx, cy);
    }
  }
  return key;
}

TEST(Reorder, HilbertKeyIsTheRotateAndFlipWalk) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-10.0, 1010.0);  // beyond the box on both sides: clamped
  for (int i = 0; i < 1000000; ++i) {
    const double x = u(rng), y = u(rng);
    ASSERT_EQ(hilbert_key(x, y, 0, 0, 1000, 1000), reference_hilbert_key(x, y, 0, 0, 1000, 1000)) << x << " " << y;
  }
  for (double x : {0.0, 1.0, 999.0, 1000.0})
    for (double y : {0.0, 1.0, 999.0, 1000.0}) EXPECT_EQ(hilbert_key(x, y, 0, 0, 1000, 1000), reference_hilbert_key(x, y, 0, 0, 1000, 1000));
  EXPECT_EQ(hilbert_key(5, 5, 5, 5, 5, 5), 0u);  // an empty box
  // The curve visits every cell once: a 2^16 x 2^16 grid's corner 256 x 256 block gets 65 536 keys below 2^16.
  std::vector<bool> seen(1 << 16);
  for (int cx = 0; cx < 256; ++cx)
    for (int cy = 0; cy < 256; ++cy) {
      const std::uint32_t k = hilbert_key(cx, cy, 0, 0, 65535, 65535);
      ASSERT_LT(k, 1u << 16);
      ASSERT_FALSE(seen[k]);
      seen[k] = true;
    }
}

TEST(Reorder, SmallTinIsInHilbertOrderAndComesBack) { check_order(test::random_terrain(2000, 5), 2000); }

TEST(Reorder, LargeTinSortedOnTwoThreadsIsInHilbertOrderAndComesBack) {
  check_order(test::random_terrain(60000, 6), 60000);  // ~120 k triangles: above the two-thread size
}

TEST(Reorder, EqualKeysKeepTheirOldOrder) {
  // Clusters of points far closer than one Hilbert cell of a 1 km extent share their keys.
  std::vector<Vec3> pts = {{0, 0, 0}, {1000, 0, 0}, {0, 1000, 0}, {1000, 1000, 0}};
  for (int c = 0; c < 20; ++c)
    for (int k = 0; k < 5; ++k) pts.push_back({100.0 + 40 * c + 1e-4 * k, 500 + 1e-4 * (k * k % 3), 1.0 * k});
  check_order(triangulate(pts).tin, pts.size());
}

}  // namespace
}  // namespace tinopt
