// Which pieces of the lines' arrangement (triangulate/line_arrangement.h) a tile inserts: those that pass
// near its loaded cells, and the rings whole. The plan indexes the pieces by cell (index_line_cells) into
// constraints.bin; a tile reads the cells it asks about and nothing else (LineIndex). The finality test
// (tile_source.h) asks the index about what a tile left out, so that a tile loads the cells of every piece
// that could change a triangle it keeps. Private to pipeline/.
#pragma once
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

// Each breakline piece by the cells of points along it half a cell apart, each vertex that no piece uses by
// its cell. Rings, and pieces with a vertex where no tile is (beyond the job's cells `all`, or in a tile
// without points: tile 0 counts those vertices), are always inserted.
LineCells index_line_cells(const LineArrangement& lines, const TileJob& job, const TileGrid& g, const CellBox& all);

class LineIndex {
 public:
  // Opens constraints.bin: its header and the entries every tile inserts now, each cell when first asked.
  explicit LineIndex(const std::string& path);

  // The lines a TIN of the loaded cells inserts, all of them (triangulate() with no choice): the chosen
  // vertices and pieces in the order of the whole arrangement, which is the order they are inserted in,
  // with the numbers that name them in every tile. Valid until the next call.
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

  ConstraintsFile file_;
  std::unordered_map<std::pair<std::int64_t, std::int64_t>, std::vector<std::uint32_t>, CellHash> listed_, cells_;  // (gx, gy)
  std::unordered_map<std::uint32_t, ConstraintsFile::Vertex> vertices_;  // by their index in the whole arrangement
  std::unordered_map<std::uint32_t, LineArrangement::Piece> pieces_;     // the same, ends named likewise
  LineArrangement chosen_;
  std::vector<std::uint32_t> chosen_vertices_, chosen_pieces_;  // of the whole arrangement, ascending
};

}  // namespace tinopt
