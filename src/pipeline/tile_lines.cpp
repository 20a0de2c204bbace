#include "pipeline/tile_lines.h"

#include <algorithm>
#include <cmath>
#include <map>

#include "core/error.h"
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

// A point of the box on no ring piece, and its side among the rings: the box's centre, or failing that one of
// a fixed sequence of points spread over the box, away from its edges. `band`: the ring pieces whose heights
// meet the box's (the others neither cross a ray from it nor hold it).
RingReference ring_reference(const LineArrangement& lines, const std::vector<std::uint32_t>& band, const TileBox& box) {
  for (int k = 0; k < 256; ++k) {
    const double fx = 0.05 + 0.9 * std::fmod(0.5 + k * 0.6180339887498949, 1.0);
    const double fy = 0.05 + 0.9 * std::fmod(0.5 + k * 0.7548776662466927, 1.0);
    RayCrossings ray{{box.x0 + fx * (box.x1 - box.x0), box.y0 + fy * (box.y1 - box.y0), 0}};
    for (std::uint32_t j : band) ray.add(lines.vertices[lines.pieces[j].a], lines.vertices[lines.pieces[j].b]);
    if (ray.on == 0) return {ray.p, ray.crossings % 2 == 1};
  }
  throw Error("tiles plan: 256 points of a tile lie on its rings: an internal error");
}

}  // namespace

void RayCrossings::add(const Vec3& u, const Vec3& v) {
  const int o = orient2d(u, v, p);
  if (o == 0 && std::min(u.x, v.x) <= p.x && p.x <= std::max(u.x, v.x) && std::min(u.y, v.y) <= p.y &&
      p.y <= std::max(u.y, v.y)) {
    ++on;
    return;
  }
  if ((u.y > p.y) == (v.y > p.y)) return;
  // Left of the piece taken upwards: the piece crosses the ray to the right of p.
  crossings += (u.y < v.y ? o : -o) > 0;
}

LineCells index_line_cells(const LineArrangement& lines, const TileJob& job, const TileGrid& g, const CellBox& all) {
  auto cell = [&](double v) { return static_cast<std::int64_t>(std::floor(v / g.cell)); };
  auto within = [&](const Vec3& p) {
    const std::int64_t gx = cell(p.x), gy = cell(p.y);
    const TileKey k = g.tile_of(p.x, p.y);
    return gx >= all.x0 - 1 && gx <= all.x1 && gy >= all.y0 - 1 && gy <= all.y1 && job.tile_at(k.col, k.row) >= 0;
  };
  LineCells out;
  // A ring is inserted whole or not at all: with a piece every tile inserts, every tile inserts it.
  std::vector<std::uint8_t> ring_always(lines.lines - lines.breaklines, 0);
  for (const LineArrangement::Piece& piece : lines.pieces)
    if (piece.ring && (!within(lines.vertices[piece.a]) || !within(lines.vertices[piece.b])))
      ring_always[piece.line - lines.breaklines] = 1;
  std::vector<std::uint8_t> used(lines.vertices.size(), 0);
  std::vector<std::pair<std::int64_t, std::int64_t>> at;  // (gy, gx)
  for (std::size_t k = 0; k < lines.pieces.size(); ++k) {
    const LineArrangement::Piece& piece = lines.pieces[k];
    used[piece.a] = used[piece.b] = 1;
    const Vec3 &p = lines.vertices[piece.a], &q = lines.vertices[piece.b];
    if (piece.ring ? ring_always[piece.line - lines.breaklines] != 0 : !within(p) || !within(q)) {
      out.always.push_back(static_cast<std::uint32_t>(k));
      continue;
    }
    // The cells of samples half a cell apart: every cell the piece passes through is next to one of them.
    const int steps = static_cast<int>(std::ceil(2 * std::hypot(q.x - p.x, q.y - p.y) / g.cell)) + 1;
    at.clear();
    for (int s = 0; s <= steps; ++s) {
      const double f = static_cast<double>(s) / steps;
      at.push_back({cell(p.y + f * (q.y - p.y)), cell(p.x + f * (q.x - p.x))});
    }
    std::sort(at.begin(), at.end());
    at.erase(std::unique(at.begin(), at.end()), at.end());
    for (const auto& c : at) out.cells[c].push_back(static_cast<std::uint32_t>(k));
  }
  for (std::size_t v = 0; v < lines.vertices.size(); ++v) {
    if (used[v]) continue;
    const Vec3& p = lines.vertices[v];
    (within(p) ? out.cells[{cell(p.y), cell(p.x)}] : out.always).push_back(static_cast<std::uint32_t>(v) | kCellVertex);
  }
  if (lines.lines > lines.breaklines) {
    // The ring pieces by the rows of tiles their heights span: a tile's reference tests its own row's only.
    std::map<std::int64_t, std::vector<std::uint32_t>> rows;
    for (std::size_t k = 0; k < lines.pieces.size(); ++k) {
      const LineArrangement::Piece& piece = lines.pieces[k];
      if (!piece.ring) continue;
      const double ya = lines.vertices[piece.a].y, yb = lines.vertices[piece.b].y;
      for (std::int64_t r = g.index(std::min(ya, yb)); r <= g.index(std::max(ya, yb)); ++r)
        rows[r].push_back(static_cast<std::uint32_t>(k));
    }
    const std::vector<std::uint32_t> none;
    for (const TileInfo& t : job.tiles) {
      const auto it = rows.find(t.row);
      out.references.push_back(ring_reference(lines, it == rows.end() ? none : it->second, tile_box(g, t)));
    }
    // Tile 0 owns the triangles with no corner in a tile (tiles.h), wherever they lie, and inserts every ring
    // for them. There are none when every vertex of the lines lies in a tile.
    if (!out.references.empty())
      out.references[0].every_ring = !std::all_of(lines.vertices.begin(), lines.vertices.end(), within);
  }
  return out;
}

LineIndex::LineIndex(const std::string& path, int tile) : path_(path), tile_(tile), file_(path) {
  for (std::uint32_t e : file_.always()) read_entry(e);
  chosen_.breaklines = file_.breaklines();
  chosen_.lines = file_.lines();
  chosen_.part = true;
  if (file_.lines() > file_.breaklines()) reference_ = file_.reference(static_cast<std::uint64_t>(tile));
}

const std::array<std::uint32_t, 2>& LineIndex::ring_pieces(std::uint32_t r) {
  const auto it = rings_.find(r);
  if (it != rings_.end()) return it->second;
  const std::array<std::uint32_t, 2> range = file_.ring(r);
  for (std::uint32_t k = range[0]; k < range[0] + range[1]; ++k) {
    read_entry(k);
    if (pieces_.at(k).line != file_.breaklines() + r)
      throw Error(path_ + ": ring " + std::to_string(r) + " names piece " + std::to_string(k) + " of another line");
  }
  return rings_.emplace(r, range).first->second;
}

void LineIndex::read_entry(std::uint32_t e) {
  auto vertex = [&](std::uint32_t v) {
    if (!vertices_.count(v)) vertices_.emplace(v, file_.vertex(v));
  };
  if (e & kCellVertex) return vertex(e & ~kCellVertex);
  if (pieces_.count(e)) return;
  const LineArrangement::Piece p = file_.piece(e);
  pieces_.emplace(e, p);
  vertex(static_cast<std::uint32_t>(p.a));
  vertex(static_cast<std::uint32_t>(p.b));
}

const std::vector<std::uint32_t>& LineIndex::listed(std::int64_t gx, std::int64_t gy) {
  const auto it = listed_.find({gx, gy});
  if (it != listed_.end()) return it->second;
  std::vector<std::uint32_t> list = file_.cell(gx, gy);
  for (std::uint32_t e : list) read_entry(e);
  return listed_.emplace(std::pair{gx, gy}, std::move(list)).first->second;
}

const std::vector<std::uint32_t>& LineIndex::cell(std::int64_t gx, std::int64_t gy) {
  const auto it = cells_.find({gx, gy});
  if (it != cells_.end()) return it->second;
  std::vector<std::uint32_t> near = listed(gx, gy);  // its vertices, and the pieces of its 3 x 3 cells
  for (std::int64_t dy = -1; dy <= 1; ++dy)
    for (std::int64_t dx = -1; dx <= 1; ++dx)
      if (dx != 0 || dy != 0)
        for (std::uint32_t e : listed(gx + dx, gy + dy))
          if (!(e & kCellVertex)) near.push_back(e);
  std::sort(near.begin(), near.end());
  near.erase(std::unique(near.begin(), near.end()), near.end());
  return cells_.emplace(std::pair{gx, gy}, std::move(near)).first->second;
}

const LineArrangement& LineIndex::choose(const CellSet& loaded) {
  chosen_vertices_.clear();
  chosen_pieces_.clear();
  auto take = [&](std::uint32_t e) {
    if (e & kCellVertex) return chosen_vertices_.push_back(e & ~kCellVertex);
    chosen_pieces_.push_back(e);
    const LineArrangement::Piece& p = pieces_.at(e);
    chosen_vertices_.push_back(static_cast<std::uint32_t>(p.a));
    chosen_vertices_.push_back(static_cast<std::uint32_t>(p.b));
  };
  for (std::uint32_t e : file_.always()) take(e);
  for (const auto& [gy, gx] : loaded.cells)
    for (std::uint32_t e : cell(gx, gy)) take(e);
  // The rings that pass near, whole; or every ring where the plan says so (tile 0, when a line vertex lies
  // where no tile is).
  std::vector<std::uint32_t> rings;
  if (reference_.every_ring) {
    for (std::uint32_t r = 0; r < file_.lines() - file_.breaklines(); ++r) rings.push_back(r);
  } else {
    for (std::uint32_t k : chosen_pieces_)
      if (const LineArrangement::Piece& p = pieces_.at(k); p.ring) rings.push_back(static_cast<std::uint32_t>(p.line - file_.breaklines()));
  }
  std::sort(rings.begin(), rings.end());
  rings.erase(std::unique(rings.begin(), rings.end()), rings.end());
  for (std::uint32_t r : rings) {
    const std::array<std::uint32_t, 2> range = ring_pieces(r);
    for (std::uint32_t k = range[0]; k < range[0] + range[1]; ++k) take(k);
  }
  for (auto* ids : {&chosen_vertices_, &chosen_pieces_}) {
    std::sort(ids->begin(), ids->end());
    ids->erase(std::unique(ids->begin(), ids->end()), ids->end());
  }
  // What the rings left out put the tile in: its side among all rings at its reference point, less its side
  // among the rings chosen.
  RayCrossings ray{reference_.p};
  for (std::uint32_t k : chosen_pieces_)
    if (const LineArrangement::Piece& p = pieces_.at(k); p.ring)
      ray.add(position(static_cast<std::uint32_t>(p.a)), position(static_cast<std::uint32_t>(p.b)));
  if (ray.on > 0) throw Error(path_ + ": tile " + std::to_string(tile_) + "'s reference point lies on a ring");
  chosen_.beyond_inside = reference_.inside != (ray.crossings % 2 == 1);
  // In the whole arrangement's order, so that the TIN is the one its choice of these would give.
  LineArrangement& a = chosen_;
  for (auto* v : {&a.kind, &a.sets_z, &a.made}) v->clear();
  a.vertices.clear(), a.number.clear(), a.z_spread.clear(), a.pieces.clear(), a.points_at.clear();
  auto local = [&](Index v) {
    const auto u = static_cast<std::uint32_t>(v);
    return static_cast<Index>(std::lower_bound(chosen_vertices_.begin(), chosen_vertices_.end(), u) - chosen_vertices_.begin());
  };
  for (std::uint32_t v : chosen_vertices_) vertices_.at(v).append_to(a);
  for (std::uint32_t k : chosen_pieces_) {
    LineArrangement::Piece p = pieces_.at(k);
    p.a = local(p.a), p.b = local(p.b);
    a.pieces.push_back(p);
  }
  return a;
}

bool LineIndex::breaks(std::int64_t gx, std::int64_t gy, const Vec3& a, const Vec3& b, const Vec3& c,
                       const std::function<bool(const Vec3&)>& hidden) {
  const std::vector<std::uint32_t>& list = cell(gx, gy);
  auto chosen = [](const std::vector<std::uint32_t>& ids, std::uint32_t k) { return std::binary_search(ids.begin(), ids.end(), k); };
  auto in_circle = [&](std::uint32_t v) {
    return !chosen(chosen_vertices_, v) && incircle(a, b, c, position(v)) >= 0 && !hidden(position(v));
  };
  for (std::uint32_t e : list) {
    if (e & kCellVertex) {
      if (in_circle(e & ~kCellVertex)) return true;
      continue;
    }
    if (chosen(chosen_pieces_, e)) continue;
    const LineArrangement::Piece& p = pieces_.at(e);
    const auto pa = static_cast<std::uint32_t>(p.a), pb = static_cast<std::uint32_t>(p.b);
    if (in_circle(pa) || in_circle(pb) || meets(position(pa), position(pb), a, b, c)) return true;
  }
  return false;
}

}  // namespace tinopt
