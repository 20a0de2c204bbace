#include "triangulate/trim.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <utility>

namespace tinopt {
namespace {

std::uint64_t edge_key(Index a, Index b) {
  if (a > b) std::swap(a, b);
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(a)) << 32) | static_cast<std::uint32_t>(b);
}

// The longest edge of t in XY, squared, leaving out the constrained ones (sorted keys).
double longest_edge_squared(const Tin& tin, const Triangle& t, const std::vector<std::uint64_t>& constrained) {
  double m = 0;
  for (Index i = 0; i < 3; ++i) {
    if (!constrained.empty() && std::binary_search(constrained.begin(), constrained.end(), edge_key(t[i], t[next3(i)])))
      continue;
    const Vec3& a = tin.vertices[t[i]];
    const Vec3& b = tin.vertices[t[next3(i)]];
    m = std::max(m, (a.x - b.x) * (a.x - b.x) + (a.y - b.y) * (a.y - b.y));
  }
  return m;
}

// A triangle's place in the peeling order: its corners' XY, sorted. Not its index, so that every part of a
// TIN that holds the triangle and its neighbours (a tile with its halo) peels it the same way.
std::array<double, 6> order_key(const Tin& tin, Index t) {
  std::array<std::pair<double, double>, 3> c;
  for (int k = 0; k < 3; ++k) c[k] = {tin.vertices[tin.triangles[t][k]].x, tin.vertices[tin.triangles[t][k]].y};
  std::sort(c.begin(), c.end());
  return {c[0].first, c[0].second, c[1].first, c[1].second, c[2].first, c[2].second};
}

// Removes the triangles `goes(t)` names (asked again whenever a neighbour went), repeatedly, unless that
// would leave a corner without a triangle or pinch the TIN; `candidates` are the ones to ask first, in
// order_key order, a removed triangle's neighbours next (the smallest key first).
// Returns the triangles removed; compacts the TIN and `constrained` when any went.
template <class Goes>
std::size_t peel(Tin& tin, std::vector<Index> candidates, Goes&& goes, std::vector<std::array<Index, 2>>* constrained,
                 std::vector<char>* removed_out = nullptr) {
  const std::size_t nt = tin.triangles.size();
  std::vector<char> removed(nt, 0), boundary(tin.vertices.size(), 0);
  for (std::size_t t = 0; t < nt; ++t)
    for (Index i = 0; i < 3; ++i)
      if (tin.neighbours[t][i] == kNone) boundary[tin.triangles[t][next3(i)]] = boundary[tin.triangles[t][prev3(i)]] = 1;
  // Corner i of t may go when its fan stays one fan with t gone: t is one end of it (exactly one of
  // t's two edges at the corner is on the boundary), or the corner is interior (its fan is closed).
  auto removable = [&](std::size_t t) {
    for (Index i = 0; i < 3; ++i) {
      const bool before = tin.neighbours[t][prev3(i)] == kNone, after = tin.neighbours[t][next3(i)] == kNone;
      if (before && after) return false;                                   // its last triangle
      if (!before && !after && boundary[tin.triangles[t][i]]) return false;  // would pinch
    }
    return true;
  };
  std::vector<Index>& work = candidates;
  auto later = [&](Index a, Index b) { return order_key(tin, a) > order_key(tin, b); };
  std::sort(work.begin(), work.end(), later);  // taken from the back: the smallest key first
  std::size_t count = 0;
  while (!work.empty()) {
    const Index t = work.back();
    work.pop_back();
    if (removed[t] || !goes(static_cast<std::size_t>(t)) || !removable(t)) continue;
    removed[t] = 1;
    ++count;
    Triangle next{kNone, kNone, kNone};
    for (Index i = 0; i < 3; ++i) {
      boundary[tin.triangles[t][i]] = 1;
      const Index n = tin.neighbours[t][i];
      if (n == kNone) continue;
      tin.neighbours[n][neighbour_slot(tin.neighbours[n], t)] = kNone;
      next[i] = n;
    }
    // Refused before for a pinch, which an edge gone at the corner can lift, or not on the boundary yet.
    std::sort(next.begin(), next.end(), [&](Index a, Index b) { return b == kNone ? a != kNone : a != kNone && later(a, b); });
    for (Index n : next)
      if (n != kNone) work.push_back(n);
  }
  if (removed_out) *removed_out = removed;
  if (count == 0) return 0;
  // A constrained edge can only be lost with a removed triangle: only those triangles' edges are checked.
  std::vector<std::uint64_t> lost;
  if (constrained) {
    for (std::size_t t = 0; t < nt; ++t)
      if (removed[t])
        for (Index i = 0; i < 3; ++i) lost.push_back(edge_key(tin.triangles[t][i], tin.triangles[t][next3(i)]));
    std::sort(lost.begin(), lost.end());
    lost.erase(std::unique(lost.begin(), lost.end()), lost.end());
  }
  std::vector<Index> id(nt, kNone);
  Index m = 0;
  for (std::size_t t = 0; t < nt; ++t)
    if (!removed[t]) id[t] = m++;
  std::size_t out = 0;
  for (std::size_t t = 0; t < nt; ++t) {
    if (removed[t]) continue;
    Triangle nb = tin.neighbours[t];
    for (Index& n : nb) n = n == kNone ? kNone : id[n];
    tin.triangles[out] = tin.triangles[t];
    tin.neighbours[out] = nb;
    ++out;
  }
  tin.triangles.resize(out);
  tin.neighbours.resize(out);
  if (constrained) {
    std::vector<char> still(lost.size(), 0);  // an edge of a removed triangle that a kept one also has
    for (const Triangle& t : tin.triangles)
      for (Index i = 0; i < 3; ++i) {
        const std::uint64_t k = edge_key(t[i], t[next3(i)]);
        const auto it = std::lower_bound(lost.begin(), lost.end(), k);
        if (it != lost.end() && *it == k) still[it - lost.begin()] = 1;
      }
    std::erase_if(*constrained, [&](const std::array<Index, 2>& e) {
      const std::uint64_t k = edge_key(e[0], e[1]);
      const auto it = std::lower_bound(lost.begin(), lost.end(), k);
      return it != lost.end() && *it == k && !still[it - lost.begin()];
    });
  }
  return count;
}

std::vector<std::uint64_t> sorted_keys(const std::vector<std::array<Index, 2>>* constrained) {
  std::vector<std::uint64_t> keys;
  if (constrained)
    for (const auto& e : *constrained) keys.push_back(edge_key(e[0], e[1]));
  std::sort(keys.begin(), keys.end());
  return keys;
}

// The smallest height over base of t over its boundary edges that are not constrained (HUGE_VAL: none).
double sliver_ratio(const Tin& tin, std::size_t t, const std::vector<std::uint64_t>& constrained) {
  double r = HUGE_VAL;
  const Triangle& tri = tin.triangles[t];
  for (Index i = 0; i < 3; ++i) {
    if (tin.neighbours[t][i] != kNone) continue;
    const Index ia = tri[next3(i)], ib = tri[prev3(i)];
    if (!constrained.empty() && std::binary_search(constrained.begin(), constrained.end(), edge_key(ia, ib))) continue;
    const Vec3 &a = tin.vertices[ia], &b = tin.vertices[ib], &c = tin.vertices[tri[i]];
    const double bx = b.x - a.x, by = b.y - a.y, cx = c.x - a.x, cy = c.y - a.y;
    r = std::min(r, std::abs(bx * cy - by * cx) / (bx * bx + by * by));  // height over base
  }
  return r;
}

}  // namespace

double hull_sliver_ratio(const Tin& tin, std::size_t t) { return sliver_ratio(tin, t, {}); }

std::vector<char> long_triangles(const Tin& tin, double max_edge, const std::vector<std::array<Index, 2>>* constrained) {
  std::vector<char> is_long(tin.triangles.size(), 0);
  if (!(max_edge > 0)) return is_long;
  const std::vector<std::uint64_t> keys = sorted_keys(constrained);
  for (std::size_t t = 0; t < tin.triangles.size(); ++t)
    is_long[t] = longest_edge_squared(tin, tin.triangles[t], keys) > max_edge * max_edge;
  return is_long;
}

TrimResult trim_long_triangles(Tin& tin, double max_edge, std::vector<std::array<Index, 2>>* constrained,
                               std::vector<char>* removed) {
  TrimResult r;
  if (removed) removed->assign(tin.triangles.size(), 0);
  if (!(max_edge > 0)) return r;
  const std::vector<char> is_long = long_triangles(tin, max_edge, constrained);
  std::vector<Index> candidates;
  for (std::size_t t = 0; t < is_long.size(); ++t)
    if (is_long[t]) candidates.push_back(static_cast<Index>(t));
  const std::size_t long_ones = candidates.size();
  r.removed = peel(tin, std::move(candidates), [&](std::size_t t) { return is_long[t] != 0; }, constrained, removed);
  r.kept = long_ones - r.removed;
  return r;
}

std::size_t trim_hull_slivers(Tin& tin, double max_ratio, std::vector<std::array<Index, 2>>* constrained) {
  if (!(max_ratio > 0)) return 0;
  const std::vector<std::uint64_t> keys = sorted_keys(constrained);
  std::vector<Index> candidates;
  for (std::size_t t = 0; t < tin.triangles.size(); ++t)
    if (sliver_ratio(tin, t, keys) < max_ratio) candidates.push_back(static_cast<Index>(t));
  return peel(tin, std::move(candidates), [&](std::size_t t) { return sliver_ratio(tin, t, keys) < max_ratio; },
              constrained);
}

}  // namespace tinopt
