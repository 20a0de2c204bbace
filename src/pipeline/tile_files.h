// The binary files of a tiled job (pipeline/tiles.h), little-endian, doubles bit-exact.
//
// Tile points (tiles/ID.bin): "TINOPTP1", int64 col, int64 row, uint32 cells per side C, uint64 count[C*C]
// (row-major from the tile's lower left), then x y z doubles cell by cell, in input order within a cell.
// The points are in the job's geometry frame (z scaled, lon/lat projected); with lon/lat input, tiles/ID.lonlat
// holds the points as read, x y z doubles in the same order ("TINOPTO1", uint64 count first).
// Tile result (results/ID/tin.bin): "TINOPTR3", uint64 vertices, each uint64 global id + x y z doubles (in the
// frame), uint8 1 when the lon/lat as read follow (x y z doubles per vertex) else 0, then for the Delaunay and
// the optimised TIN: uint64 triangles, each 3 int32 into those vertices; then uint64 constrained edges, each 2
// int32, and uint64 breakline edges, each 3 int32 (from, to, line).
// Constraints (constraints.bin): the lines' arrangement (triangulate/line_arrangement.h), in the frame, the 2D
// lines draped by the plan: "TINOPTC2", uint64 breaklines, uint64 lines; uint64 vertices V, then V x y z
// doubles, V int64 numbers, V uint8 kinds, V uint8 z flags, V double crossing spreads; uint64 line points P,
// then P int32 vertices, P uint8 first flags; uint64 pieces, each int32 a, int32 b, uint32 line, uint8 flags
// (1 ring, 2 has z).
#pragma once
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "core/constraints.h"
#include "core/tin.h"
#include "core/vec3.h"
#include "triangulate/line_arrangement.h"

namespace tinopt {

struct TilePointsHeader {
  std::int64_t col = 0, row = 0;
  int cells = 0;
  std::vector<std::uint64_t> counts;  // cells * cells
  std::vector<std::uint64_t> offsets; // first point of each cell (cells * cells + 1)
};

// Writes points (already ordered by cell, `counts` per cell) to path through a temporary file.
void write_tile_points(const std::string& path, std::int64_t col, std::int64_t row, int cells,
                       const std::vector<std::uint64_t>& counts, const std::vector<Vec3>& points);

// The header; checks it against the file's size before anything is allocated from it.
TilePointsHeader read_tile_header(const std::string& path);

// Appends the points of cells [cx0, cx1) x [cy0, cy1) of the tile (clamped to the tile), with their global
// ids (id_base + position in the file), to points and ids.
void read_tile_cells(const std::string& path, const TilePointsHeader& h, int cx0, int cy0, int cx1, int cy1,
                     std::uint64_t id_base, std::vector<Vec3>& points, std::vector<std::uint64_t>& ids);

// The originals beside a tile's points file, and the originals of some of its points (positions in the file).
std::string tile_originals_path(const std::string& points_path);
void write_tile_originals(const std::string& path, const std::vector<Vec3>& points);
std::vector<Vec3> read_tile_originals(const std::string& path, const std::vector<std::uint64_t>& positions);

struct TileShare {
  std::vector<std::uint64_t> ids;  // global id of each vertex
  std::vector<Vec3> vertices;      // in the geometry frame
  std::vector<Vec3> original;      // lon/lat input: each vertex as read (else empty)
  std::vector<Triangle> delaunay, optimized;
  std::vector<std::array<Index, 2>> constrained;     // the constrained edges of owned triangles (both TINs have them)
  std::vector<std::array<Index, 3>> breakline_edges; // {from, to, line}: consecutive vertices of a breakline's chain
};
void write_tile_share(const std::string& path, const TileShare& share);
TileShare read_tile_share(const std::string& path);

void write_tile_constraints(const std::string& path, const LineArrangement& lines);
LineArrangement read_tile_constraints(const std::string& path);

}  // namespace tinopt
