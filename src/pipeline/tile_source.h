// A tiled job's points read back by cells (pipeline/tiles.h), and the test that a triangle is final: shared by
// tiles run and by the plan, which drapes 2D lines on the TIN of every point. Private to pipeline/.
#pragma once
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <map>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "core/error.h"
#include "core/predicates.h"
#include "pipeline/tile_files.h"
#include "pipeline/tile_grid.h"
#include "pipeline/tile_lines.h"
#include "pipeline/tile_share.h"
#include "pipeline/tiles.h"

namespace tinopt {

inline std::int64_t floor_div(std::int64_t a, std::int64_t b) { return a / b - ((a % b != 0) && ((a < 0) != (b < 0))); }

// Global cells: cell (gx, gy) is cell (gx - 16 col, gy - 16 row) of tile (col, row).
struct CellBox {
  std::int64_t x0 = 0, y0 = 0, x1 = 0, y1 = 0;  // [x0, x1) x [y0, y1)
};

// The cells a tile has loaded: its own, its halo, and what the checks asked for (a strip along the hull,
// the cells of a point inside a circle). Ordered, so that the same cells load the same points in the same order.
struct CellSet {
  std::set<std::pair<std::int64_t, std::int64_t>> cells;  // (gy, gx)
  bool contains(std::int64_t gx, std::int64_t gy) const { return cells.count({gy, gx}) > 0; }
  void add(const CellBox& b, const CellBox& all) {
    for (std::int64_t gy = std::max(b.y0, all.y0); gy < std::min(b.y1, all.y1); ++gy)
      for (std::int64_t gx = std::max(b.x0, all.x0); gx < std::min(b.x1, all.x1); ++gx) cells.insert({gy, gx});
  }
};

// The cells of the job's tiles' box.
inline CellBox job_cells(const TileJob& job) {
  CellBox all{INT64_MAX, INT64_MAX, INT64_MIN, INT64_MIN};
  for (const TileInfo& t : job.tiles) {
    all.x0 = std::min(all.x0, t.col * kTileCells), all.x1 = std::max(all.x1, (t.col + 1) * kTileCells);
    all.y0 = std::min(all.y0, t.row * kTileCells), all.y1 = std::max(all.y1, (t.row + 1) * kTileCells);
  }
  return all;
}

class PointSource {
 public:
  PointSource(const TileJob& job) : job_(job), grid_(job.tile_size), all_(job_cells(job)) {}
  const TileGrid& grid() const { return grid_; }
  const CellBox& all() const { return all_; }
  std::string path(int id) const { return (std::filesystem::path(job_.dir) / "tiles" / (std::to_string(id) + ".bin")).string(); }

  const TilePointsHeader& header(int id) {
    auto it = headers_.find(id);
    if (it == headers_.end()) {
      TilePointsHeader h = read_tile_header(path(id));
      const TileInfo& t = job_.tiles[id];
      if (h.col != t.col || h.row != t.row || h.cells != kTileCells || h.offsets.back() != t.points)
        throw Error(path(id) + ": does not match the manifest's tile " + std::to_string(id));
      it = headers_.emplace(id, std::move(h)).first;
    }
    return it->second;
  }

  // Every point of the cells, runs of neighbouring cells of one tile row read at once, with its global id.
  void load(const CellSet& set, std::vector<Vec3>& points, std::vector<std::uint64_t>& ids) {
    for (auto it = set.cells.begin(); it != set.cells.end();) {
      const auto [gy, gx] = *it;
      const std::int64_t col = floor_div(gx, kTileCells), row = floor_div(gy, kTileCells);
      std::int64_t end = gx + 1;
      for (++it; it != set.cells.end() && it->first == gy && it->second == end && floor_div(end, kTileCells) == col; ++it)
        ++end;
      const int id = job_.tile_at(col, row);
      if (id < 0) continue;
      read_tile_cells(path(id), header(id), static_cast<int>(gx - col * kTileCells), static_cast<int>(gy - row * kTileCells),
                      static_cast<int>(end - col * kTileCells), static_cast<int>(gy - row * kTileCells) + 1,
                      std::uint64_t(id) << kTileIdShift, points, ids);
    }
  }

  // The points of one global cell (empty when no tile holds it), read once.
  const std::vector<Vec3>& cell(std::int64_t gx, std::int64_t gy) {
    const auto key = std::pair{gx, gy};
    auto it = cells_.find(key);
    if (it != cells_.end()) return it->second;
    std::vector<Vec3> pts;
    const std::int64_t col = floor_div(gx, kTileCells), row = floor_div(gy, kTileCells);
    const int id = job_.tile_at(col, row);
    if (id >= 0) {
      const TilePointsHeader& h = header(id);
      const std::size_t k = static_cast<std::size_t>((gy - row * kTileCells) * kTileCells + (gx - col * kTileCells));
      if (h.counts[k] > 0) {
        std::vector<std::uint64_t> ids;
        read_tile_cells(path(id), h, static_cast<int>(gx - col * kTileCells), static_cast<int>(gy - row * kTileCells),
                        static_cast<int>(gx - col * kTileCells) + 1, static_cast<int>(gy - row * kTileCells) + 1, 0,
                        pts, ids);
        ++cells_read_;
      }
    }
    return cells_.emplace(key, std::move(pts)).first->second;
  }
  std::size_t cells_read() const { return cells_read_; }

 private:
  const TileJob& job_;
  TileGrid grid_;
  CellBox all_;
  std::map<int, TilePointsHeader> headers_;
  std::map<std::pair<std::int64_t, std::int64_t>, std::vector<Vec3>> cells_;
  std::size_t cells_read_ = 0;
};


// Whether the constrained edge u-v hides p from the inside of the triangle (a, b, c): p strictly on one side of
// its line, the corners on the other or on it, and within the angle at p that u and v span. Then every segment
// from p to a point inside the triangle crosses the open edge, and p cannot change the constrained Delaunay
// triangle (CGAL: its circumcircle holds no vertex visible from its inside).
inline bool hides(const Vec3& u, const Vec3& v, const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const int side = orient2d(u, v, p);
  if (side == 0) return false;
  const int turn = orient2d(p, u, v);
  for (const Vec3* q : {&a, &b, &c}) {
    if (orient2d(u, v, *q) == side) return false;
    const int o1 = orient2d(p, u, *q), o2 = orient2d(p, *q, v);
    if ((o1 != 0 && o1 != turn) || (o2 != 0 && o2 != turn)) return false;
  }
  return true;
}

// The constrained edges of a TIN by the cells their boxes cover: the ones that may hide a point (hides above).
class Blockers {
 public:
  Blockers() = default;
  Blockers(const Tin& tin, const std::vector<std::array<Index, 2>>& edges, const TileGrid& g) : g_(g.cell) {
    for (const auto& e : edges) {
      const Vec3 &u = tin.vertices[e[0]], &v = tin.vertices[e[1]];
      const auto id = static_cast<std::uint32_t>(edges_.size());
      edges_.push_back({u, v});
      for (std::int64_t gy = cell(std::min(u.y, v.y)); gy <= cell(std::max(u.y, v.y)); ++gy)
        for (std::int64_t gx = cell(std::min(u.x, v.x)); gx <= cell(std::max(u.x, v.x)); ++gx) cells_[{gx, gy}].push_back(id);
    }
  }
  bool empty() const { return edges_.empty(); }
  // The edges whose boxes meet the cells of `box`.
  std::vector<std::array<Vec3, 2>> in(const CellBox& box) const {
    std::vector<std::uint32_t> ids;
    for (auto it = cells_.lower_bound({box.x0, box.y0}); it != cells_.end() && it->first.first < box.x1; ++it)
      if (it->first.second >= box.y0 && it->first.second < box.y1) ids.insert(ids.end(), it->second.begin(), it->second.end());
    std::sort(ids.begin(), ids.end());
    ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
    std::vector<std::array<Vec3, 2>> out;
    for (std::uint32_t k : ids) out.push_back(edges_[k]);
    return out;
  }

 private:
  std::int64_t cell(double v) const { return static_cast<std::int64_t>(std::floor(v / g_)); }
  double g_ = 1;
  std::vector<std::array<Vec3, 2>> edges_;
  std::map<std::pair<std::int64_t, std::int64_t>, std::vector<std::uint32_t>> cells_;  // (gx, gy)
};

// Whether the triangle (a, b, c) is final: no point of a cell outside `loaded` lies in its circumcircle or on it,
// unless a constrained edge hides it (hides above).
// When one does, the cells to load next go into `more`: that point's cell, and the circle's whole box when it
// is small, so that the next round settles the neighbourhood at once.
// With `lines`, what a tile's choice of pieces left out counts as well (LineIndex::breaks).
inline bool is_final(const Vec3& a, const Vec3& b, const Vec3& c, const CellSet& loaded, PointSource& src, CellSet& more,
                     const Blockers& constrained = {}, LineIndex* lines = nullptr) {
  const double bx = b.x - a.x, by = b.y - a.y, cx = c.x - a.x, cy = c.y - a.y;
  const double d = 2 * (bx * cy - by * cx);
  const double b2 = bx * bx + by * by, c2 = cx * cx + cy * cy;
  const double ux = a.x + (cy * b2 - by * c2) / d, uy = a.y + (bx * c2 - cx * b2) / d;
  const double r = std::hypot(ux - a.x, uy - a.y) * (1 + 1e-9) + 1e-300;
  const TileGrid& g = src.grid();
  const CellBox& all = src.all();
  // The cells the circle's box touches, within the job's cells (a degenerate circle: all of them).
  auto cell_of = [&](double v) {
    const double k = std::floor(v / g.cell);
    return static_cast<std::int64_t>(std::clamp(k, -9e15, 9e15));
  };
  CellBox box = all;
  if (std::isfinite(ux) && std::isfinite(uy) && std::isfinite(r))
    box = {std::max(cell_of(ux - r), all.x0), std::max(cell_of(uy - r), all.y0),
           std::min(cell_of(ux + r) + 1, all.x1), std::min(cell_of(uy + r) + 1, all.y1)};
  // The offending cell nearest the triangle: a big circle can hold many points far away, and loading the
  // nearest one first changes the triangle, so the next round asks again with a smaller circle.
  const double mx = (a.x + b.x + c.x) / 3, my = (a.y + b.y + c.y) / 3;
  // The constrained edges that could hide a point of the circle, found when the first point in it is.
  std::vector<std::array<Vec3, 2>> blockers;
  bool found = constrained.empty();
  auto hidden = [&](const Vec3& p) {
    if (!found) blockers = constrained.in(box), found = true;
    for (const auto& [u, v] : blockers)
      if (hides(u, v, p, a, b, c)) return true;
    return false;
  };
  // A whole cell behind one edge (what an edge hides is convex: its four corners suffice), so that the
  // points behind a long breakline or ring are not tested one by one. The margin covers the rounding of
  // the cell bounds the tile files use (tile_grid.h).
  auto cell_hidden = [&](double x0, double y0) {
    if (constrained.empty()) return false;
    if (!found) blockers = constrained.in(box), found = true;
    const double m = 1e-6 * g.cell, x1 = x0 + g.cell + m, y1 = y0 + g.cell + m;
    x0 -= m, y0 -= m;
    for (const auto& [u, v] : blockers)
      if (hides(u, v, {x0, y0, 0}, a, b, c) && hides(u, v, {x1, y0, 0}, a, b, c) && hides(u, v, {x0, y1, 0}, a, b, c) &&
          hides(u, v, {x1, y1, 0}, a, b, c))
        return true;
    return false;
  };
  double best = HUGE_VAL;
  CellBox nearest{};
  for (std::int64_t gy = box.y0; gy < box.y1; ++gy)
    for (std::int64_t gx = box.x0; gx < box.x1; ++gx) {
      if (loaded.contains(gx, gy)) continue;
      // The cell's rectangle against the circle first.
      const double x0 = static_cast<double>(gx) * g.cell, y0 = static_cast<double>(gy) * g.cell;
      const double dx = std::max({x0 - ux, 0.0, ux - (x0 + g.cell)}), dy = std::max({y0 - uy, 0.0, uy - (y0 + g.cell)});
      if (std::isfinite(r) && dx * dx + dy * dy > r * r) continue;
      const double dist = std::hypot(x0 + g.cell / 2 - mx, y0 + g.cell / 2 - my);
      if (dist >= best || cell_hidden(x0, y0)) continue;
      bool breaks = false;
      for (const Vec3& p : src.cell(gx, gy))
        if (incircle(a, b, c, p) >= 0 && !hidden(p)) {
          breaks = true;
          break;
        }
      if (!breaks && lines != nullptr) breaks = lines->breaks(gx, gy, a, b, c, hidden);
      if (breaks) best = dist, nearest = {gx, gy, gx + 1, gy + 1};
    }
  if (best == HUGE_VAL) return true;
  more.add(nearest, all);
  if ((box.x1 - box.x0) * (box.y1 - box.y0) <= 64) more.add(box, all);
  return false;
}

}  // namespace tinopt
