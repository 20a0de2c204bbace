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
// lines draped by the plan, indexed by cell so that a tile reads only what lies near it: "TINOPTC4", uint64
// breaklines, lines, vertices V, pieces P, tiles' reference points T, always-inserted entries A, cells C, cell
// entries E; then V vertices of 48 bytes (x y z doubles, int64 number, double crossing spread, uint8 kind, uint8
// z flag, uint8 1 when a line point made it, a zero byte, uint32 line points there); P pieces of 16 bytes (int32
// a, int32 b, uint32 line, uint8 flags: 1 ring, 2 has z; 3 zero bytes); lines - breaklines rings of 8 bytes
// (uint32 first piece, uint32 pieces: a ring's pieces follow one another); T reference points of 24 bytes, one
// per tile (x y doubles, uint8 1 when the rings put it inside, uint8 1 when it inserts every ring, 6 zero
// bytes); A uint32 entries; C cells of 24 bytes (int64 gx, int64 gy, uint64 first entry), ordered by (gy, gx),
// each holding the entries up to the next cell's first; E uint32 entries. An entry names a piece, or with bit
// 31 set a vertex that no piece uses (pipeline/tile_lines.h says which cells list what).
#pragma once
#include <array>
#include <cstdint>
#include <map>
#include <memory>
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
  struct {
    std::size_t vertices = 0, delaunay = 0, optimized = 0, constrained = 0, breakline_edges = 0;
  } counts;  // the file's, also when read_tile_share passed over those parts
};
void write_tile_share(const std::string& path, const TileShare& share);
// The whole file, or only the vertices (ids, points, originals) or only the rest; every part is checked.
enum class ShareParts { All, Vertices, Triangles };
TileShare read_tile_share(const std::string& path, ShareParts parts = ShareParts::All);

// Which entries (pieces, or kCellVertex | vertex) each cell (gy, gx) lists, and those every tile inserts.
inline constexpr std::uint32_t kCellVertex = 0x80000000u;
// A point of a tile's box on no ring, and whether the rings put it inside (even-odd): where a tile that leaves
// rings out learns what those put it in (pipeline/tile_lines.h). every_ring: the tile inserts every ring.
struct RingReference {
  Vec3 p;
  bool inside = false, every_ring = false;
};
struct LineCells {
  std::map<std::pair<std::int64_t, std::int64_t>, std::vector<std::uint32_t>> cells;  // (gy, gx)
  std::vector<std::uint32_t> always;
  std::vector<RingReference> references;  // per tile of the job
};
void write_tile_constraints(const std::string& path, const LineArrangement& lines, const LineCells& cells);

// constraints.bin read a record at a time: the header and the always-inserted entries when opened, a cell's
// entries, a vertex or a piece when asked. Every record is checked as it is read.
class ConstraintsFile {
 public:
  struct Vertex {
    Vec3 p;
    std::int64_t number = 0;
    double z_spread = 0;
    std::uint8_t kind = 0, sets_z = 0, made = 0;  // LineArrangement's kind, sets_z and made
    std::uint32_t line_points = 0;               // LineArrangement::points_at
    void append_to(LineArrangement& a) const;    // as a's next vertex
  };
  explicit ConstraintsFile(const std::string& path);
  ~ConstraintsFile();
  std::uint64_t breaklines() const { return breaklines_; }
  std::uint64_t lines() const { return lines_; }
  std::uint64_t vertices() const { return vertices_; }
  std::uint64_t pieces() const { return pieces_; }
  std::uint64_t cells() const { return cells_; }
  std::uint64_t references() const { return references_; }
  const std::vector<std::uint32_t>& always() const { return always_; }
  Vertex vertex(std::uint32_t v);
  LineArrangement::Piece piece(std::uint32_t k);
  std::array<std::uint32_t, 2> ring(std::uint64_t r);  // ring r's first piece and its piece count
  RingReference reference(std::uint64_t tile);
  // The entries of cell (gx, gy) (none when it lists none), found by bisection; cell_at reads the i-th cell.
  std::vector<std::uint32_t> cell(std::int64_t gx, std::int64_t gy);
  std::vector<std::uint32_t> cell_at(std::uint64_t i, std::int64_t& gx, std::int64_t& gy);

 private:
  struct Impl;
  std::unique_ptr<Impl> in_;
  std::uint64_t breaklines_ = 0, lines_ = 0, vertices_ = 0, pieces_ = 0, references_ = 0, cells_ = 0, entries_ = 0;
  std::uint64_t vertex_at_ = 0, piece_at_ = 0, ring_at_ = 0, reference_at_ = 0, cell_at_ = 0, entry_at_ = 0;  // byte offsets
  std::vector<std::uint32_t> always_;
  void check_entry(std::uint64_t at, std::uint32_t e) const;
  std::vector<std::uint32_t> entries_of(std::uint64_t i, std::uint64_t first);  // of the i-th cell, which starts at `first`
};

// The whole file as an arrangement, its line points by vertex only (points_at, made; no line_vertex), every
// record and cell read and checked (tests, fuzzing).
LineArrangement read_tile_constraints(const std::string& path);

}  // namespace tinopt
