// What one tile keeps of its TIN (pipeline/tiles.h's ownership and locking rules), shared by tiles run and
// tiles merge.
#pragma once
#include <array>
#include <cstdint>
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

struct TileBox {
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0;  // [x0, x1) x [y0, y1)
};
inline TileBox tile_box(const TileGrid& g, const TileInfo& t) {
  return {g.x0(t.col), g.y0(t.row), g.x0(t.col + 1), g.y0(t.row + 1)};
}

// The tile that owns each triangle of `tin` (vertices named by vid): 1 where it is `tile`.
std::vector<char> owned_triangles(const TileJob& job, const TileGrid& grid, const Tin& tin,
                                  const std::vector<std::uint64_t>& vid, int tile);

// Every edge of a triangle with a corner outside the tile (or within 1e-9 L of its border): the optimiser
// leaves them, so that it changes only triangles no other tile sees. Sorted vertex pairs, a < b.
std::vector<std::array<Index, 2>> seam_edges(const Tin& tin, const TileBox& core);

// The triangles of `tin` with a corner inside the tile (as seam_edges decides inside), as a TIN of their own.
struct SubTin {
  Tin tin;
  std::vector<Index> vertex;         // sub vertex -> vertex of the whole TIN
  std::vector<std::size_t> triangle; // sub triangle -> triangle of the whole TIN it was
};
SubTin tile_sub_tin(const Tin& tin, const TileBox& core);
// `tin` with the triangles `sub` came from replaced by sub's (same count; neighbours not rebuilt).
Tin put_back(const Tin& tin, const SubTin& sub);

// The owned triangles of both TINs with the vertices they use, sorted by global id.
TileShare make_share(const Tin& delaunay, const std::vector<char>& owned, const Tin& optimized,
                     const std::vector<char>& owned_optimized, const std::vector<std::uint64_t>& vid);

// One TIN of a share, with its neighbours.
Tin share_tin(const TileShare& share, bool optimized);

}  // namespace tinopt
