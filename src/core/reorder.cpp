#include "core/reorder.h"

#include <algorithm>
#include <array>
#include <limits>
#include <numeric>
#include <utility>

#include "core/fork_join.h"

namespace tinopt {

namespace {

// The classic rotate-and-flip walk of the curve, four levels at a time. The walk's state is whether the
// remaining bits of x and y are swapped (bit 0) and complemented (bit 1); entry [state][x nibble][y nibble]
// holds the next 8 bits of the key and the state after those four levels. Branch-free, and a quarter of the
// steps: a triangle's key cost about 50 ns with a branch per level.
constexpr std::array<std::uint16_t, 4 * 256> make_hilbert_table() {
  std::array<std::uint16_t, 4 * 256> table{};
  for (int state = 0; state < 4; ++state)
    for (int xn = 0; xn < 16; ++xn)
      for (int yn = 0; yn < 16; ++yn) {
        int swapped = state & 1, complemented = state >> 1, key = 0;
        for (int b = 3; b >= 0; --b) {
          const int bx = (xn >> b) & 1, by = (yn >> b) & 1;
          const int rx = (swapped ? by : bx) ^ complemented, ry = (swapped ? bx : by) ^ complemented;
          key = (key << 2) | ((3 * rx) ^ ry);
          if (ry == 0) {
            complemented ^= rx;
            swapped ^= 1;
          }
        }
        table[(state << 8) | (xn << 4) | yn] = static_cast<std::uint16_t>(key | ((swapped | complemented << 1) << 8));
      }
  return table;
}
constexpr std::array<std::uint16_t, 4 * 256> kHilbertSteps = make_hilbert_table();

}  // namespace

std::uint32_t hilbert_key(double x, double y, double x_lo, double y_lo, double x_hi, double y_hi) {
  constexpr std::uint32_t side = 1u << 16;
  auto cell = [](double v, double lo, double hi) {
    const double f = hi > lo ? (v - lo) / (hi - lo) : 0.0;
    return static_cast<std::uint32_t>(std::clamp(f, 0.0, 1.0) * (side - 1));
  };
  const std::uint32_t cx = cell(x, x_lo, x_hi), cy = cell(y, y_lo, y_hi);
  std::uint32_t key = 0, state = 0;
  for (int shift = 12; shift >= 0; shift -= 4) {
    const std::uint32_t step = kHilbertSteps[state << 8 | ((cx >> shift) & 15) << 4 | ((cy >> shift) & 15)];
    key = key << 8 | (step & 255);
    state = step >> 8;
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

  // A triangle's key is its centroid's. Its corners lie anywhere in memory (the caller's vertex order is
  // the input's), so the loop asks for them 16 triangles ahead, and runs on two threads.
  std::vector<std::uint32_t> triangle_key(tin.triangles.size());
  for_halves(triangle_key.size(), [&](std::size_t lo, std::size_t hi) {
    for (std::size_t t = lo; t < hi; ++t) {
      if (t + 16 < hi)
        for (Index v : tin.triangles[t + 16]) __builtin_prefetch(&tin.vertices[v]);
      const Triangle& tri = tin.triangles[t];
      const Vec3 &a = tin.vertices[tri[0]], &b = tin.vertices[tri[1]], &c = tin.vertices[tri[2]];
      triangle_key[t] = hilbert_key((a.x + b.x + c.x) / 3, (a.y + b.y + c.y) / 3, xl, yl, xh, yh);
    }
  });
  // The two sorts are independent, so large TINs run them at once.
  std::vector<Index> old_v, old_t;
  const bool split = worth_two_threads(tin.triangles.size());
  in_halves(split, [&](int k) {
    if (k == 0) {
      std::vector<std::uint32_t> key(tin.vertices.size());
      for (std::size_t i = 0; i < key.size(); ++i) key[i] = hilbert_key(tin.vertices[i].x, tin.vertices[i].y, xl, yl, xh, yh);
      old_v = sorted_by(key);
    }
    if (k == 1 || !split) old_t = sorted_by(triangle_key);
  });
  std::vector<std::uint32_t>().swap(triangle_key);  // freed now (`= {}` would keep its capacity)
  // Both renumberings gather from random places: ask for the rows 16 steps ahead, and for the rows a row
  // points to 8 steps ahead.
  std::vector<Index> new_v(old_v.size());
  std::vector<Vec3> vertices(tin.vertices.size());
  for_halves(old_v.size(), [&](std::size_t lo, std::size_t hi) {  // the halves write different rows
    for (std::size_t i = lo; i < hi; ++i) {
      if (i + 16 < hi) {
        __builtin_prefetch(&tin.vertices[old_v[i + 16]]);
        __builtin_prefetch(&new_v[old_v[i + 16]], 1);
      }
      new_v[old_v[i]] = static_cast<Index>(i);
      vertices[i] = tin.vertices[old_v[i]];
    }
  });
  tin.vertices = std::move(vertices);

  const std::size_t nt = old_t.size();
  std::vector<Index> new_t(nt);
  for_halves(nt, [&](std::size_t lo, std::size_t hi) {
    for (std::size_t i = lo; i < hi; ++i) {
      if (i + 16 < hi) __builtin_prefetch(&new_t[old_t[i + 16]], 1);
      new_t[old_t[i]] = static_cast<Index>(i);
    }
  });
  std::vector<Triangle> triangles(nt), neighbours(nt);
  for_halves(nt, [&](std::size_t lo, std::size_t hi) {  // each row written once: the halves never meet
    for (std::size_t i = lo; i < hi; ++i) {
      if (i + 16 < hi) {
        __builtin_prefetch(&tin.triangles[old_t[i + 16]]);
        __builtin_prefetch(&tin.neighbours[old_t[i + 16]]);
      }
      if (i + 8 < hi) {
        const Index ahead = old_t[i + 8];
        for (int k = 0; k < 3; ++k) {
          __builtin_prefetch(&new_v[tin.triangles[ahead][k]]);
          if (tin.neighbours[ahead][k] != kNone) __builtin_prefetch(&new_t[tin.neighbours[ahead][k]]);
        }
      }
      for (int k = 0; k < 3; ++k) {
        triangles[i][k] = new_v[tin.triangles[old_t[i]][k]];
        const Index n = tin.neighbours[old_t[i]][k];
        neighbours[i][k] = n == kNone ? kNone : new_t[n];
      }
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
