// What one tile keeps of its TIN (pipeline/tiles.h's ownership and locking rules), shared by tiles run and
// tiles merge.
#pragma once
#include <array>
#include <cstdint>
#include <functional>
#include <limits>
#include <vector>

#include "core/tin.h"
#include "pipeline/tile_files.h"
#include "pipeline/tile_grid.h"
#include "pipeline/tiles.h"

namespace tinopt {

// A vertex's global id: the id of the tile whose file holds the point, << kTileIdShift, | its position there.
inline constexpr int kTileIdShift = 40;
inline constexpr std::uint64_t kNoGlobalId = std::numeric_limits<std::uint64_t>::max();
// The tile id of the vertices the lines made (breakline and ring points, crossings): their global id is
// kConstraintTile << kTileIdShift | their TriangulateResult::constraint_vertex_number, the same in every tile,
// since the plan arranged the lines once (triangulate/line_arrangement.h).
inline constexpr std::uint64_t kConstraintTile = (std::uint64_t{1} << (64 - kTileIdShift)) - 1;

struct TileBox {
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0;  // [x0, x1) x [y0, y1)
};
inline TileBox tile_box(const TileGrid& g, const TileInfo& t) {
  return {g.x0(t.col), g.y0(t.row), g.x0(t.col + 1), g.y0(t.row + 1)};
}

// Whether p lies within w of a grid line: the seam band, which tiles merge optimises again once every tile is
// done, with the rest locked, so that the triangles across a seam (locked in both tiles) are optimised too.
inline bool in_seam_band(const Vec3& p, const TileGrid& g, double w) {
  const std::int64_t cx = g.index(p.x), cy = g.index(p.y);
  return p.x - g.x0(cx) < w || g.x0(cx + 1) - p.x < w || p.y - g.y0(cy) < w || g.y0(cy + 1) - p.y < w;
}

// Whether every corner of t lies in the seam band: the triangles the seam pass may change, whose contour pieces
// therefore come from the merge, not from the tiles.
inline bool in_seam_band(const std::vector<Vec3>& vertices, const Triangle& t, const TileGrid& g, double w) {
  return in_seam_band(vertices[t[0]], g, w) && in_seam_band(vertices[t[1]], g, w) && in_seam_band(vertices[t[2]], g, w);
}

// The tile that owns each triangle of `tin` (vertices named by vid): 1 where it is `tile`.
std::vector<char> owned_triangles(const TileJob& job, const TileGrid& grid, const Tin& tin,
                                  const std::vector<std::uint64_t>& vid, int tile);

// The corners the tiles' optimiser may move: inside the tile, farther than 1e-9 L from its border.
inline bool inside_tile(const Vec3& p, const TileBox& core) {
  const double m = 1e-9 * (core.x1 - core.x0);
  return p.x > core.x0 + m && p.x < core.x1 - m && p.y > core.y0 + m && p.y < core.y1 - m;
}
using VertexTest = std::function<bool(const Vec3&)>;

// Every edge of a triangle with a corner that fails `free`: the optimiser leaves them, so that a tile changes
// only triangles no other tile sees, and the seam pass only the band. Sorted vertex pairs, a < b.
std::vector<std::array<Index, 2>> locked_edges(const Tin& tin, const VertexTest& free);

// The triangles of `tin` with a corner that passes `free`, as a TIN of their own.
struct SubTin {
  Tin tin;
  std::vector<Index> vertex;         // sub vertex -> vertex of the whole TIN
  std::vector<Index> triangle;       // sub triangle -> triangle of the whole TIN it was
};
SubTin sub_tin(const Tin& tin, const VertexTest& free);
// Appends the edges (vertex pairs of the whole TIN, e.g. its constrained edges) that lie in `sub` to `locked`,
// as pairs of sub's vertices (a < b).
void lock_in_sub(const SubTin& sub, const std::vector<std::array<Index, 2>>& edges, std::vector<std::array<Index, 2>>& locked);
// `tin` with the triangles `sub` came from replaced by sub's (same count; neighbours not rebuilt).
Tin put_back(const Tin& tin, const SubTin& sub);
// The same in place, without a second copy of the TIN. When both `tin` and `sub` have their neighbours, so
// does the result: sub's own inside it, and across sub's boundary the triangles that were there (found by the
// edge, whatever slot or triangle of sub now holds it); else the neighbours are dropped.
void put_back_into(Tin& tin, const SubTin& sub);

// The owned triangles of both TINs with the vertices they use, sorted by global id.
TileShare make_share(const Tin& delaunay, const std::vector<char>& owned, const Tin& optimized,
                     const std::vector<char>& owned_optimized, const std::vector<std::uint64_t>& vid);

// The triangles that `keep` accepts, as a TIN of their own over just the vertices they use (with its
// neighbours), and those vertices' global ids: what contour_pieces takes.
struct PartTin {
  Tin tin;
  std::vector<std::uint64_t> ids;
};
PartTin part_tin(const std::vector<Vec3>& vertices, const std::vector<std::uint64_t>& ids,
                 const std::vector<Triangle>& triangles, const std::function<bool(const Triangle&)>& keep);

}  // namespace tinopt
