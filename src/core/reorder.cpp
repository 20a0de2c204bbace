#include "core/reorder.h"

#include <algorithm>
#include <limits>
#include <numeric>
#include <utility>

#include "core/fork_join.h"

namespace tinopt {

std::uint32_t hilbert_key(double x, double y, double x_lo, double y_lo, double x_hi, double y_hi) {
  constexpr std::uint32_t side = 1u << 16;
  auto cell = [](double v, double lo, double hi) {
    const double f = hi > lo ? (v - lo) / (hi - lo) : 0.0;
    return static_cast<std::uint32_t>(std::clamp(f, 0.0, 1.0) * (side - 1));
  };
  std::uint32_t cx = cell(x, x_lo, x_hi), cy = cell(y, y_lo, y_hi), key = 0;
  for (std::uint32_t s = side / 2; s > 0; s /= 2) {  // the classic rotate-and-flip walk
    const std::uint32_t rx = (cx & s) ? 1 : 0, ry = (cy & s) ? 1 : 0;
    key += s * s * ((3 * rx) ^ ry);
    if (ry == 0) {
      if (rx == 1) cx = side - 1 - cx, cy = side - 1 - cy;
      std::swap(cx, cy);
    }
  }
  return key;
}

namespace {

// Indices 0..n-1 sorted by key, ties by index: a stable LSD radix sort, 3 passes of 11 bits (std::sort of
// (key, index) pairs took a tenth of a greedy run's set-up at 1 M triangles).
std::vector<Index> sorted_by(const std::vector<std::uint32_t>& key) {
  const std::size_t n = key.size();
  std::vector<Index> order(n), next(n);
  for (std::size_t i = 0; i < n; ++i) order[i] = static_cast<Index>(i);
  for (int shift = 0; shift < 33; shift += 11) {
    std::vector<std::size_t> start(2049, 0);
    for (std::size_t i = 0; i < n; ++i) ++start[((key[i] >> shift) & 2047) + 1];
    for (std::size_t d = 1; d < start.size(); ++d) start[d] += start[d - 1];
    for (std::size_t i = 0; i < n; ++i) next[start[(key[order[i]] >> shift) & 2047]++] = order[i];
    order.swap(next);
  }
  return order;
}

}  // namespace

Reordering reorder_for_locality(Tin& tin) {
  double xl = std::numeric_limits<double>::infinity(), yl = xl, xh = -xl, yh = -xl;
  for (const Vec3& v : tin.vertices) xl = std::min(xl, v.x), yl = std::min(yl, v.y), xh = std::max(xh, v.x), yh = std::max(yh, v.y);

  // The two orders are independent (a triangle's key is its centroid's), so large TINs sort both at once.
  std::vector<Index> old_v, old_t;
  auto vertex_order = [&] {
    std::vector<std::uint32_t> key(tin.vertices.size());
    for (std::size_t i = 0; i < key.size(); ++i) key[i] = hilbert_key(tin.vertices[i].x, tin.vertices[i].y, xl, yl, xh, yh);
    old_v = sorted_by(key);
  };
  auto triangle_order = [&] {
    std::vector<std::uint32_t> key(tin.triangles.size());
    for (std::size_t t = 0; t < key.size(); ++t) {
      const Triangle& tri = tin.triangles[t];
      const Vec3 &a = tin.vertices[tri[0]], &b = tin.vertices[tri[1]], &c = tin.vertices[tri[2]];
      key[t] = hilbert_key((a.x + b.x + c.x) / 3, (a.y + b.y + c.y) / 3, xl, yl, xh, yh);
    }
    old_t = sorted_by(key);
  };
  const bool split = worth_two_threads(tin.triangles.size());
  in_halves(split, [&](int k) {
    if (k == 0) vertex_order();
    if (k == 1 || !split) triangle_order();
  });
  std::vector<Index> new_v(old_v.size());
  for (std::size_t i = 0; i < old_v.size(); ++i) new_v[old_v[i]] = static_cast<Index>(i);
  std::vector<Vec3> vertices(tin.vertices.size());
  for (std::size_t i = 0; i < old_v.size(); ++i) vertices[i] = tin.vertices[old_v[i]];
  tin.vertices = std::move(vertices);

  std::vector<Index> new_t(old_t.size());
  for (std::size_t i = 0; i < old_t.size(); ++i) new_t[old_t[i]] = static_cast<Index>(i);
  std::vector<Triangle> triangles(old_t.size()), neighbours(old_t.size());
  const std::size_t nt = old_t.size();
  for_halves(nt, [&](std::size_t lo, std::size_t hi) {  // each row written once: the halves never meet
    for (std::size_t i = lo; i < hi; ++i)
      for (int k = 0; k < 3; ++k) {
        triangles[i][k] = new_v[tin.triangles[old_t[i]][k]];
        const Index n = tin.neighbours[old_t[i]][k];
        neighbours[i][k] = n == kNone ? kNone : new_t[n];
      }
  });
  tin.triangles = std::move(triangles);
  tin.neighbours = std::move(neighbours);
  return {old_v, old_t};
}

void restore_order(Tin& tin, const Reordering& order) {
  std::vector<Vec3> vertices(tin.vertices.size());
  for (std::size_t i = 0; i < order.old_vertex.size(); ++i) vertices[order.old_vertex[i]] = tin.vertices[i];
  tin.vertices = std::move(vertices);
  std::vector<Triangle> triangles(tin.triangles.size()), neighbours(tin.triangles.size());
  const std::size_t nt = order.old_triangle.size();
  for_halves(nt, [&](std::size_t lo, std::size_t hi) {  // each slot written once: the halves never meet
    for (std::size_t i = lo; i < hi; ++i) {
      const Index slot = order.old_triangle[i];
      for (int k = 0; k < 3; ++k) {
        triangles[slot][k] = order.old_vertex[tin.triangles[i][k]];
        const Index n = tin.neighbours[i][k];
        neighbours[slot][k] = n == kNone ? kNone : order.old_triangle[n];
      }
    }
  });
  tin.triangles = std::move(triangles);
  tin.neighbours = std::move(neighbours);
}

}  // namespace tinopt
