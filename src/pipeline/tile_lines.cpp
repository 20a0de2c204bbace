#include "pipeline/tile_lines.h"

#include <algorithm>
#include <cmath>

#include "core/predicates.h"
#include "pipeline/tile_source.h"

namespace tinopt {
namespace {

// Whether the segment pq meets the closed triangle abc.
bool meets(const Vec3& p, const Vec3& q, const Vec3& a, const Vec3& b, const Vec3& c) {
  const int s = orient2d(a, b, c) >= 0 ? 1 : -1;
  auto inside = [&](const Vec3& x) { return s * orient2d(a, b, x) >= 0 && s * orient2d(b, c, x) >= 0 && s * orient2d(c, a, x) >= 0; };
  if (inside(p) || inside(q)) return true;
  auto crosses = [&](const Vec3& u, const Vec3& v) {
    const int o1 = orient2d(p, q, u), o2 = orient2d(p, q, v), o3 = orient2d(u, v, p), o4 = orient2d(u, v, q);
    return o1 * o2 <= 0 && o3 * o4 <= 0 && !(o1 == 0 && o2 == 0);  // collinear: an end inside, seen above
  };
  return crosses(a, b) || crosses(b, c) || crosses(c, a);
}

}  // namespace

LineIndex::LineIndex(const LineArrangement& lines, const TileJob& job, const TileGrid& g, const CellBox& all)
    : lines_(&lines) {
  auto cell = [&](double v) { return static_cast<std::int64_t>(std::floor(v / g.cell)); };
  auto within = [&](const Vec3& p) {
    const std::int64_t gx = cell(p.x), gy = cell(p.y);
    const TileKey k = g.tile_of(p.x, p.y);
    return gx >= all.x0 - 1 && gx <= all.x1 && gy >= all.y0 - 1 && gy <= all.y1 && job.tile_at(k.col, k.row) >= 0;
  };
  std::vector<std::uint8_t> used(lines.vertices.size(), 0);
  std::vector<std::pair<std::int64_t, std::int64_t>> at;
  for (std::size_t k = 0; k < lines.pieces.size(); ++k) {
    const LineArrangement::Piece& piece = lines.pieces[k];
    used[piece.a] = used[piece.b] = 1;
    const Vec3 &p = lines.vertices[piece.a], &q = lines.vertices[piece.b];
    if (piece.ring || !within(p) || !within(q)) {
      always_.push_back(static_cast<std::uint32_t>(k));
      continue;
    }
    // Samples half a cell apart, each with the 3 x 3 cells around it: every cell the piece passes through.
    const int steps = static_cast<int>(std::ceil(2 * std::hypot(q.x - p.x, q.y - p.y) / g.cell)) + 1;
    at.clear();
    for (int s = 0; s <= steps; ++s) {
      const double f = static_cast<double>(s) / steps;
      const std::int64_t gx = cell(p.x + f * (q.x - p.x)), gy = cell(p.y + f * (q.y - p.y));
      for (std::int64_t dy = -1; dy <= 1; ++dy)
        for (std::int64_t dx = -1; dx <= 1; ++dx) at.push_back({gx + dx, gy + dy});
    }
    std::sort(at.begin(), at.end());
    at.erase(std::unique(at.begin(), at.end()), at.end());
    for (const auto& c : at) cells_[c].push_back(static_cast<std::uint32_t>(k));
  }
  for (std::size_t v = 0; v < lines.vertices.size(); ++v) {
    if (used[v]) continue;
    const Vec3& p = lines.vertices[v];
    (within(p) ? cells_[{cell(p.x), cell(p.y)}] : always_).push_back(static_cast<std::uint32_t>(v) | kVertex);
  }
}

LineChoice LineIndex::choose(const CellSet& loaded) const {
  if (empty()) return {};
  const LineArrangement& a = *lines_;
  LineChoice c;
  c.piece.assign(a.pieces.size(), 0);
  c.vertex.assign(a.vertices.size(), 0);
  auto take = [&](std::uint32_t e) {
    if (e & kVertex) {
      c.vertex[e & ~kVertex] = 1;
      return;
    }
    c.piece[e] = 1;
    c.vertex[a.pieces[e].a] = c.vertex[a.pieces[e].b] = 1;
  };
  for (std::uint32_t k : always_) take(k);
  for (const auto& [gy, gx] : loaded.cells) {
    const auto it = cells_.find({gx, gy});
    if (it != cells_.end())
      for (std::uint32_t e : it->second) take(e);
  }
  return c;
}

bool LineIndex::breaks(std::int64_t gx, std::int64_t gy, const LineChoice& chosen, const Vec3& a, const Vec3& b,
                       const Vec3& c, const std::function<bool(const Vec3&)>& hidden) const {
  if (empty()) return false;
  const auto it = cells_.find({gx, gy});
  if (it == cells_.end()) return false;
  const LineArrangement& l = *lines_;
  auto in_circle = [&](Index v) { return !chosen.vertex[v] && incircle(a, b, c, l.vertices[v]) >= 0 && !hidden(l.vertices[v]); };
  for (std::uint32_t e : it->second) {
    if (e & kVertex) {
      if (in_circle(static_cast<Index>(e & ~kVertex))) return true;
      continue;
    }
    if (chosen.piece[e]) continue;
    const LineArrangement::Piece& p = l.pieces[e];
    if (in_circle(p.a) || in_circle(p.b) || meets(l.vertices[p.a], l.vertices[p.b], a, b, c)) return true;
  }
  return false;
}

}  // namespace tinopt
