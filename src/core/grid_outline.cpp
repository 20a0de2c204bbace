#include "core/grid_outline.h"

#include <algorithm>
#include <array>
#include <cstdint>
#include <unordered_map>

namespace tinopt {
namespace {

// Corner k of cell (c, r): 0 (c, r), 1 (c + 1, r), 2 (c, r + 1), 3 (c + 1, r + 1). A cell's mask has bit k
// set when it holds the triangle of its corners other than k: a full cell holds {1, 2} (diagonal 0-3).
constexpr std::array<int, 4> kDc{0, 1, 0, 1}, kDr{0, 0, 1, 1};
// The triangle without corner k, its corners counter-clockwise in (col, row).
constexpr std::array<std::array<int, 3>, 4> kCorners{{{1, 3, 2}, {0, 3, 2}, {0, 1, 3}, {0, 1, 2}}};

// The four cells around a node, counter-clockwise from +col: the cell's offset, the node's corner in it,
// and the corners on the first axis ray, the diagonal and the second axis ray.
struct Quadrant {
  int dc, dr, kv, ka, kd, kb;
};
constexpr std::array<Quadrant, 4> kQuadrants{{{0, 0, 0, 1, 3, 2}, {-1, 0, 1, 3, 2, 0}, {-1, -1, 3, 2, 0, 1}, {0, -1, 2, 0, 1, 3}}};

class Region {
 public:
  Region(const std::vector<char>& valid, std::size_t w, std::size_t h) : w_(w), h_(h) {
    if (w < 2 || h < 2) return;
    mask_.assign((w - 1) * (h - 1), 0);
    for (std::size_t r = 0; r + 1 < h; ++r)
      for (std::size_t c = 0; c + 1 < w; ++c) {
        int missing = -1, n = 0;
        for (int k = 0; k < 4; ++k)
          if (valid[(r + kDr[k]) * w + c + kDc[k]]) ++n;
          else missing = k;
        std::uint8_t& m = mask_[r * (w - 1) + c];
        if (n == 4) m = 0b0110;
        if (n == 3) m = static_cast<std::uint8_t>(1u << missing);
      }
  }

  // Drops triangles until no node's fan has two separate runs; returns how many went.
  std::size_t remove_pinches() {
    std::size_t removed = 0;
    std::vector<std::size_t> work;
    for (std::size_t v = w_ * h_; v-- > 0;) work.push_back(v);
    while (!work.empty()) {
      const std::size_t v = work.back();
      work.pop_back();
      removed += fix_node(v, work);
    }
    return removed;
  }

  std::size_t triangles() const {
    std::size_t n = 0;
    for (std::uint8_t m : mask_) n += static_cast<std::size_t>(__builtin_popcount(m));
    return n;
  }

  // Valid nodes that no triangle uses.
  std::vector<std::size_t> isolated(const std::vector<char>& valid) const {
    std::vector<char> used(w_ * h_, 0);
    for_each_triangle([&](std::size_t c, std::size_t r, int k) {
      for (int j : kCorners[k]) used[(r + kDr[j]) * w_ + c + kDc[j]] = 1;
    });
    std::vector<std::size_t> out;
    for (std::size_t v = 0; v < w_ * h_; ++v)
      if (valid[v] && !used[v]) out.push_back(v);
    return out;
  }

  std::vector<std::vector<std::size_t>> rings() const {
    std::unordered_map<std::size_t, std::size_t> next;  // boundary node -> the next one, region on the left
    for_each_triangle([&](std::size_t c, std::size_t r, int k) {
      const std::array<int, 3>& t = kCorners[k];
      for (int i = 0; i < 3; ++i) {
        const int a = t[i], b = t[(i + 1) % 3];
        if (!shared(c, r, k, a, b)) next[node(c, r, a)] = node(c, r, b);
      }
    });
    std::vector<std::size_t> starts;
    starts.reserve(next.size());
    for (const auto& [a, b] : next) starts.push_back(a);
    std::sort(starts.begin(), starts.end());
    std::vector<std::vector<std::size_t>> out;
    std::unordered_map<std::size_t, char> seen;
    for (std::size_t s : starts) {
      if (seen.count(s)) continue;
      std::vector<std::size_t> ring;
      for (std::size_t v = s; !seen.count(v); v = next.at(v)) seen[v] = 1, ring.push_back(v);
      out.push_back(std::move(ring));
    }
    return out;
  }

 private:
  std::size_t node(std::size_t c, std::size_t r, int k) const { return (r + kDr[k]) * w_ + c + kDc[k]; }

  template <class F>
  void for_each_triangle(F&& f) const {
    for (std::size_t r = 0; r + 1 < h_; ++r)
      for (std::size_t c = 0; c + 1 < w_; ++c)
        for (int k = 0; k < 4; ++k)
          if (mask_[r * (w_ - 1) + c] >> k & 1) f(c, r, k);
  }

  // The mask of cell (c + dc, r + dr), 0 outside the grid.
  std::uint8_t mask_at(std::size_t c, std::size_t r, int dc, int dr) const {
    const std::ptrdiff_t cc = static_cast<std::ptrdiff_t>(c) + dc, rr = static_cast<std::ptrdiff_t>(r) + dr;
    if (cc < 0 || rr < 0 || cc + 1 >= static_cast<std::ptrdiff_t>(w_) || rr + 1 >= static_cast<std::ptrdiff_t>(h_)) return 0;
    return mask_[static_cast<std::size_t>(rr) * (w_ - 1) + static_cast<std::size_t>(cc)];
  }

  // Whether another triangle holds the edge a-b of triangle k of cell (c, r): the other triangle of the
  // cell for a diagonal, a triangle of the cell across for a side.
  bool shared(std::size_t c, std::size_t r, int k, int a, int b) const {
    auto holds = [](std::uint8_t m, int x, int y) { return (m & ~(1u << x) & ~(1u << y)) != 0; };
    if (a + b == 3) return holds(mask_at(c, r, 0, 0) & ~(1u << k), a, b);  // diagonal 0-3 or 1-2
    const int lo = std::min(a, b), hi = std::max(a, b);
    if (lo == 0 && hi == 1) return holds(mask_at(c, r, 0, -1), 2, 3);
    if (lo == 2 && hi == 3) return holds(mask_at(c, r, 0, 1), 0, 1);
    if (lo == 0 && hi == 2) return holds(mask_at(c, r, -1, 0), 1, 3);
    return holds(mask_at(c, r, 1, 0), 0, 2);  // 1-3
  }

  // Keeps the longest run of covered sectors around node v (the first of equals), drops the triangles of
  // the others and queues their corners.
  std::size_t fix_node(std::size_t v, std::vector<std::size_t>& work) {
    const std::size_t c = v % w_, r = v / w_;
    std::array<char, 8> cover{};
    for (int q = 0; q < 4; ++q) {
      const Quadrant& Q = kQuadrants[q];
      const std::uint8_t m = mask_at(c, r, Q.dc, Q.dr);
      cover[2 * q] = (m >> Q.kb & 1) || (m >> Q.kd & 1);
      cover[2 * q + 1] = (m >> Q.ka & 1) || (m >> Q.kd & 1);
    }
    std::vector<std::pair<int, int>> runs;  // start, length
    for (int s = 0; s < 8; ++s) {
      if (!cover[s] || cover[(s + 7) % 8]) continue;
      int n = 0;
      while (n < 8 && cover[(s + n) % 8]) ++n;
      runs.push_back({s, n});
    }
    if (runs.size() < 2) return 0;
    std::size_t keep = 0;
    for (std::size_t i = 1; i < runs.size(); ++i)
      if (runs[i].second > runs[keep].second) keep = i;
    std::size_t removed = 0;
    for (std::size_t i = 0; i < runs.size(); ++i) {
      if (i == keep) continue;
      for (int j = 0; j < runs[i].second; ++j) {
        const int s = (runs[i].first + j) % 8;
        const Quadrant& Q = kQuadrants[s / 2];
        const std::size_t cc = c + static_cast<std::size_t>(Q.dc), rr = r + static_cast<std::size_t>(Q.dr);
        std::uint8_t& m = mask_[rr * (w_ - 1) + cc];
        for (int k : {s % 2 == 0 ? Q.kb : Q.ka, Q.kd}) {
          if (!(m >> k & 1)) continue;
          m = static_cast<std::uint8_t>(m & ~(1u << k));
          ++removed;
          for (int corner : kCorners[k]) work.push_back(node(cc, rr, corner));
        }
      }
    }
    return removed;
  }

  std::size_t w_, h_;
  std::vector<std::uint8_t> mask_;  // one per cell, (w - 1) * (h - 1)
};

}  // namespace

GridOutline grid_outline(const std::vector<char>& valid, std::size_t width, std::size_t height) {
  Region region(valid, width, height);
  GridOutline out;
  out.pinch_triangles = region.remove_pinches();
  out.triangles = region.triangles();
  out.isolated = region.isolated(valid);
  out.rings = region.rings();
  return out;
}

}  // namespace tinopt
