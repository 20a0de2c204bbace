// Marching triangles with stitching by topology: a segment of level k in triangle t runs from one crossed
// edge to another, and its successor is the segment of level k in the triangle across its exit edge. The
// segments are never matched by coordinates, so curves cannot fork or break at near-equal points.
#include "contour/contour.h"
#include "contour/contour_internal.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>

#include "core/error.h"
#include "core/number_list.h"
#include "core/fork_join.h"

namespace tinopt {
namespace {

// Which triangles cross which levels: triangle t crosses levels first[t] .. first[t] + count[t] - 1
// (those with zmin < level <= zmax), and their segments are numbered start[t] + (k - first[t]).
// by_level lists, for each level, the triangles that cross it, in triangle order.
struct Crossings {
  std::vector<std::uint32_t> first, count;
  std::vector<std::uint64_t> start;        // triangles + 1 offsets: segment ids
  std::vector<std::uint64_t> level_start;  // levels + 1 offsets into by_level
  std::vector<Index> by_level;
};

Crossings find_crossings(const Tin& tin, const std::vector<double>& levels) {
  const std::size_t nt = tin.triangles.size(), nl = levels.size();
  Crossings c;
  c.first.assign(nt, 0);
  c.count.assign(nt, 0);
  c.level_start.assign(nl + 1, 0);
  c.start.assign(nt + 1, 0);
  // One pass over the triangles with a binary search each, not a pass per level.
  for (std::size_t t = 0; t < nt; ++t) {
    const Triangle& tri = tin.triangles[t];
    const double a = tin.vertices[tri[0]].z, b = tin.vertices[tri[1]].z, d = tin.vertices[tri[2]].z;
    const double lo = std::min({a, b, d}), hi = std::max({a, b, d});
    if (!(lo < hi)) continue;  // flat (counts as above or below every level) or NaN
    const auto k0 = std::upper_bound(levels.begin(), levels.end(), lo) - levels.begin();
    const auto k1 = std::upper_bound(levels.begin() + k0, levels.end(), hi) - levels.begin();
    c.first[t] = static_cast<std::uint32_t>(k0);
    c.count[t] = static_cast<std::uint32_t>(k1 - k0);
    for (auto k = k0; k < k1; ++k) ++c.level_start[k + 1];
  }
  for (std::size_t t = 0; t < nt; ++t) c.start[t + 1] = c.start[t] + c.count[t];
  for (std::size_t k = 0; k < nl; ++k) c.level_start[k + 1] += c.level_start[k];
  c.by_level.resize(c.level_start[nl]);
  std::vector<std::uint64_t> fill(c.level_start.begin(), c.level_start.end() - 1);
  for (std::size_t t = 0; t < nt; ++t)
    for (std::uint32_t k = c.first[t]; k < c.first[t] + c.count[t]; ++k) c.by_level[fill[k]++] = static_cast<Index>(t);
  return c;
}

}  // namespace

namespace contour_detail {

void clean(std::vector<Vec3>& p, bool closed, bool keep_point) {
  if (closed && !p.empty()) p.pop_back();  // work on the ring without its closing point
  std::vector<Vec3> s;
  s.reserve(p.size());
  for (const Vec3& q : p) {
    if (!s.empty() && s.back() == q) continue;
    if (s.size() >= 2 && s[s.size() - 2] == q) {
      s.pop_back();
      continue;
    }
    s.push_back(q);
  }
  if (closed) {
    // The ring's seam can still hold a repeat or a spur.
    for (bool changed = true; changed && s.size() >= 2;) {
      changed = false;
      const std::size_t n = s.size();
      if (s.back() == s.front()) {
        s.pop_back();
        changed = true;
      } else if (n >= 3 && s[n - 2] == s.front()) {  // ..., X, B | X: spur tip at the back
        s.resize(n - 2);
        changed = true;
      } else if (n >= 3 && s[1] == s.back()) {  // X | B, X, ...: spur tip at the front
        s.erase(s.begin(), s.begin() + 2);
        changed = true;
      }
    }
    if (s.size() >= 3) s.push_back(s.front());
    else s.clear();
  } else if (s.size() < 2 && !keep_point) {
    s.clear();
  }
  p.swap(s);
}

}  // namespace contour_detail

namespace {

class Tracer {
 public:
  Tracer(const Tin& tin, const std::vector<double>& levels, const Crossings& c, bool clockwise, bool keep_points)
      : tin_(tin), levels_(levels), c_(c), clockwise_(clockwise), keep_points_(keep_points) {}

  // Every curve of levels [k0, k1), in order; visited has one flag per segment id (threads share it:
  // they touch different levels, so different bytes).
  void trace(std::size_t k0, std::size_t k1, std::vector<ContourLine>& out, std::vector<char>& visited) const {
    for (std::size_t k = k0; k < k1; ++k) {
      const double level = levels_[k];
      for (std::uint64_t i = c_.level_start[k]; i < c_.level_start[k + 1]; ++i) {
        const Index t0 = c_.by_level[i];
        if (visited[id(t0, k)]) continue;
        Index start = t0;
        bool closed = false;
        for (Index p = pred(t0, k); p != kNone; p = pred(p, k)) {
          if (p == t0) {
            closed = true;
            break;
          }
          start = p;
        }
        if (closed) start = t0;
        ContourLine line;
        line.level = level;
        line.level_index = k;
        line.closed = closed;
        Edges ed = edges(start, level);
        line.points.push_back(crossing(start, ed.from, level));
        if (!closed) line.from_edge = edge_key(start, ed.from);
        for (Index t = start;;) {
          visited[id(t, k)] = 1;
          ed = edges(t, level);
          line.points.push_back(crossing(t, ed.to, level));
          const Index n = succ(t, k);
          if (n == kNone || n == start) {
            if (!closed) line.to_edge = edge_key(t, ed.to);
            break;
          }
          t = n;
        }
        contour_detail::clean(line.points, closed, keep_points_ && !closed);
        if (!line.points.empty()) out.push_back(std::move(line));
      }
    }
  }

 private:
  struct Edges {
    Index from, to;  // edge slots of the triangle: the segment enters through `from`, leaves through `to`
  };

  // The segment of a triangle that crosses `level`, oriented with the high side on its right.
  Edges edges(Index t, double level) const {
    const Triangle& tri = tin_.triangles[t];
    const bool h0 = tin_.vertices[tri[0]].z >= level, h1 = tin_.vertices[tri[1]].z >= level,
               h2 = tin_.vertices[tri[2]].z >= level;
    // The lone vertex v (the one on its own side); next/prev in CCW order. Edge (prev, v) is opposite
    // next, edge (v, next) is opposite prev. A lone high vertex: from (prev, v) to (v, next).
    const Index v = (h0 != h1 && h0 != h2) ? 0 : (h1 != h0 && h1 != h2) ? 1 : 2;
    const bool lone_high = v == 0 ? h0 : v == 1 ? h1 : h2;
    Edges e = lone_high ? Edges{next3(v), prev3(v)} : Edges{prev3(v), next3(v)};
    if (clockwise_) std::swap(e.from, e.to);
    return e;
  }

  // Edge slot e of triangle t as its vertex pair, smaller index first.
  std::array<Index, 2> edge_key(Index t, Index e) const {
    const Triangle& tri = tin_.triangles[t];
    const Index a = tri[next3(e)], b = tri[prev3(e)];
    return {std::min(a, b), std::max(a, b)};
  }

  bool crosses(Index t, std::size_t k) const { return k - c_.first[t] < c_.count[t]; }

  std::uint64_t id(Index t, std::size_t k) const { return c_.start[t] + (k - c_.first[t]); }

  // The segment of level k across the exit (entry) edge, or kNone at the boundary. An inconsistently
  // wound pair of triangles ends the curve instead of corrupting it.
  Index succ(Index t, std::size_t k) const {
    const double level = levels_[k];
    const Index n = tin_.neighbours[t][edges(t, level).to];
    if (n == kNone || !crosses(n, k)) return kNone;
    return tin_.neighbours[n][edges(n, level).from] == t ? n : kNone;
  }
  Index pred(Index t, std::size_t k) const {
    const double level = levels_[k];
    const Index n = tin_.neighbours[t][edges(t, level).from];
    if (n == kNone || !crosses(n, k)) return kNone;
    return tin_.neighbours[n][edges(n, level).to] == t ? n : kNone;
  }

  // The crossing on edge slot e: computed from the endpoint below and the endpoint at or above, whichever
  // triangle asks, so both triangles of the edge get the same bits. At a vertex on the level: the vertex.
  Vec3 crossing(Index t, Index e, double level) const {
    const Triangle& tri = tin_.triangles[t];
    Vec3 lo = tin_.vertices[tri[next3(e)]], hi = tin_.vertices[tri[prev3(e)]];
    if (lo.z >= level) std::swap(lo, hi);
    if (hi.z == level) return hi;
    const double f = (level - lo.z) / (hi.z - lo.z);
    return {lo.x + f * (hi.x - lo.x), lo.y + f * (hi.y - lo.y), level};
  }

  const Tin& tin_;
  const std::vector<double>& levels_;
  const Crossings& c_;
  bool clockwise_;
  bool keep_points_;
};

}  // namespace

std::vector<double> contour_levels(double zmin, double zmax, const ContourLevels& spec, std::size_t max_levels) {
  std::vector<double> out;
  if (!spec.fixed.empty()) {
    out = spec.fixed;
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
    std::erase_if(out, [&](double z) { return !(z >= zmin && z <= zmax); });
    return out;
  }
  if (!(spec.interval > 0) || !std::isfinite(spec.interval))
    throw Error("contour interval must be a positive number, got " + format_number(spec.interval));
  if (!std::isfinite(spec.offset)) throw Error("contour offset must be finite");
  if (!(zmin <= zmax)) return out;
  double k0 = std::ceil((zmin - spec.offset) / spec.interval), k1 = std::floor((zmax - spec.offset) / spec.interval);
  // The divisions round: settle k0 and k1 against the levels actually computed.
  while (spec.offset + k0 * spec.interval < zmin) ++k0;
  while (spec.offset + (k0 - 1) * spec.interval >= zmin) --k0;
  while (spec.offset + k1 * spec.interval > zmax) --k1;
  while (spec.offset + (k1 + 1) * spec.interval <= zmax) ++k1;
  if (k1 < k0) return out;
  if (k1 - k0 + 1 > static_cast<double>(max_levels))
    throw Error("contour interval " + format_number(spec.interval) + " gives " + format_number(k1 - k0 + 1) + " levels over z " +
                format_number(zmin) + " .. " + format_number(zmax) + " (at most " + std::to_string(max_levels) + ")");
  for (double k = k0; k <= k1; ++k) out.push_back(spec.offset + k * spec.interval);
  return out;
}

long long contour_level_number(double level, const ContourLevels& spec) {
  if (!spec.fixed.empty()) {
    std::vector<double> f = spec.fixed;
    std::sort(f.begin(), f.end());
    f.erase(std::unique(f.begin(), f.end()), f.end());
    return std::lower_bound(f.begin(), f.end(), level) - f.begin();
  }
  return std::llround((level - spec.offset) / spec.interval);
}

namespace contour_detail {

std::vector<ContourLine> trace_curves(const Tin& tin, const std::vector<double>& levels, const ProgressFn& progress,
                                      int threads, bool keep_points) {
  if (!std::is_sorted(levels.begin(), levels.end()) ||
      std::adjacent_find(levels.begin(), levels.end()) != levels.end())
    throw Error("contour levels must be strictly ascending");
  if (tin.neighbours.size() != tin.triangles.size()) throw Error("contour: the TIN has no neighbour table");
  long double area = 0;
  for (const Triangle& t : tin.triangles) {
    const Vec3 &a = tin.vertices[t[0]], &b = tin.vertices[t[1]], &c = tin.vertices[t[2]];
    area += static_cast<long double>(b.x - a.x) * (c.y - a.y) - static_cast<long double>(b.y - a.y) * (c.x - a.x);
  }
  const Crossings c = find_crossings(tin, levels);
  if (progress) progress(0.3);
  const Tracer tracer(tin, levels, c, area < 0, keep_points);
  const std::size_t nl = levels.size();
  // Two threads take the levels below and above the median segment; the output does not depend on it.
  std::size_t split = nl;
  if (threads >= 2 && worth_two_threads(c.by_level.size()))
    split = static_cast<std::size_t>(
        std::upper_bound(c.level_start.begin(), c.level_start.end(), c.by_level.size() / 2) - c.level_start.begin());
  split = std::min(split, nl);
  std::vector<ContourLine> part[2];
  std::vector<char> visited(c.start.back(), 0);
  in_halves(split < nl, [&](int k) {
    if (k == 0) tracer.trace(0, split, part[0], visited);
    else tracer.trace(split, nl, part[1], visited);
  });
  part[0].insert(part[0].end(), std::make_move_iterator(part[1].begin()), std::make_move_iterator(part[1].end()));
  if (progress) progress(1.0);
  return std::move(part[0]);
}

}  // namespace contour_detail

std::vector<ContourLine> contour(const Tin& tin, const std::vector<double>& levels, const ProgressFn& progress,
                                 int threads) {
  return contour_detail::trace_curves(tin, levels, progress, threads, false);
}

}  // namespace tinopt
