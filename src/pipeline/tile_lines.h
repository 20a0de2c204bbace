// Which pieces of the lines' arrangement (triangulate/line_arrangement.h) a tile inserts: those that pass
// near its loaded cells, and of the rings every one that passes near, whole. The plan indexes the pieces by cell
// (index_line_cells) into constraints.bin; a tile reads the cells it asks about and nothing else (LineIndex). The
// finality test (tile_source.h) asks the index about what a tile left out, so that a tile loads the cells of
// every piece that could change a triangle it keeps. Private to pipeline/.
//
// Rings a tile leaves out pass through none of its loaded cells, so they meet neither the tile's box nor a
// triangle it keeps (those are final, and the finality test asks about every piece that meets one). Each such
// ring thus has the box and every kept triangle on one side. The plan gives each tile a point of its box on no
// ring and its even-odd side among all rings (RingReference); the tile counts the side among the rings it
// inserted at that point, and the difference is what the rings left out add everywhere it keeps triangles
// (LineArrangement::beyond_inside). A triangle with a corner in a tile but none of its own, which only the lines'
// vertices make where no tile is, goes to a tile that holds a corner (tiles.h): it meets that tile's box. Tile 0
// owns those with no corner in any tile, wherever they lie: where a line vertex lies outside every tile, it
// inserts every ring.
#pragma once
#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <unordered_map>
#include <vector>

#include "pipeline/tile_files.h"
#include "pipeline/tile_grid.h"
#include "pipeline/tiles.h"
#include "triangulate/line_arrangement.h"

namespace tinopt {

struct CellSet;
struct CellBox;

// Each piece by the cells of points along it half a cell apart, each vertex that no piece uses by its cell, and
// each tile's RingReference (with every_ring for tile 0 unless every line vertex lies in a tile). Pieces with a vertex where no tile is (beyond the job's cells `all`, or in a tile
// without points: tile 0 counts those vertices), and every piece of a ring with such a piece, are always inserted.
LineCells index_line_cells(const LineArrangement& lines, const TileJob& job, const TileGrid& g, const CellBox& all);

// The ring pieces (u, v) that cross the ray from p towards +x, counted by exact predicates (a piece counts
// when one end lies above p and the other not), so that the plan and a tile count alike: p is inside the rings
// counted when `crossings` is odd. `on` counts the pieces p lies on; then the count says nothing.
struct RayCrossings {
  Vec3 p;
  std::size_t crossings = 0, on = 0;
  void add(const Vec3& u, const Vec3& v);
};

class LineIndex {
 public:
  // Opens constraints.bin for tile `tile`: its header and the entries every tile inserts now, each cell when
  // first asked.
  LineIndex(const std::string& path, int tile);

  // The lines a TIN of the loaded cells inserts: the chosen vertices and pieces in the order of the whole
  // arrangement, which is the order they are inserted in, with the numbers that name them in every tile; the
  // side the rings left out put the tile on. Valid until the next call.
  const LineArrangement& choose(const CellSet& loaded);

  // Whether something the last choice left out, indexed at cell (gx, gy), changes the triangle abc in the TIN
  // of all lines: a vertex in its circumcircle (or on it) that `hidden` does not hide, or a piece that meets it.
  bool breaks(std::int64_t gx, std::int64_t gy, const Vec3& a, const Vec3& b, const Vec3& c,
              const std::function<bool(const Vec3&)>& hidden);

  std::uint64_t pieces_in_job() const { return file_.pieces(); }
  std::size_t pieces_read() const { return pieces_.size(); }

 private:
  struct CellHash {
    std::size_t operator()(const std::pair<std::int64_t, std::int64_t>& k) const {
      return std::hash<std::int64_t>()(k.first * 0x9E3779B97F4A7C15ull ^ k.second);
    }
  };
  // What the file lists at a cell (read on first ask), and what the index holds there: its vertices and the
  // pieces listed in its 3 x 3 cells, i.e. every piece that passes through it or a cell next to it (the
  // margin covers the rounding of a cell's edge).
  const std::vector<std::uint32_t>& listed(std::int64_t gx, std::int64_t gy);
  const std::vector<std::uint32_t>& cell(std::int64_t gx, std::int64_t gy);
  void read_entry(std::uint32_t e);
  const Vec3& position(std::uint32_t v) const { return vertices_.at(v).p; }

  // Ring r's pieces, each read once.
  const std::array<std::uint32_t, 2>& ring_pieces(std::uint32_t r);

  std::string path_;
  int tile_;
  ConstraintsFile file_;
  RingReference reference_;
  std::unordered_map<std::uint32_t, std::array<std::uint32_t, 2>> rings_;  // first piece and count, by ring
  std::unordered_map<std::pair<std::int64_t, std::int64_t>, std::vector<std::uint32_t>, CellHash> listed_, cells_;  // (gx, gy)
  std::unordered_map<std::uint32_t, ConstraintsFile::Vertex> vertices_;  // by their index in the whole arrangement
  std::unordered_map<std::uint32_t, LineArrangement::Piece> pieces_;     // the same, ends named likewise
  LineArrangement chosen_;
  std::vector<std::uint32_t> chosen_vertices_, chosen_pieces_;  // of the whole arrangement, ascending
};

}  // namespace tinopt
