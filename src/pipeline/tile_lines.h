// Which pieces of the lines' arrangement (triangulate/line_arrangement.h) a tile inserts: those that pass
// near its loaded cells, and the rings whole. The finality test (tile_source.h) asks this index about what a
// tile left out, so that a tile loads the cells of every piece that could change a triangle it keeps.
// Private to pipeline/.
#pragma once
#include <cstdint>
#include <functional>
#include <unordered_map>
#include <vector>

#include "pipeline/tile_grid.h"
#include "pipeline/tiles.h"
#include "triangulate/line_arrangement.h"

namespace tinopt {

struct CellSet;
struct CellBox;

class LineIndex {
 public:
  // Each breakline piece by the cells it passes through and their neighbours (the margin covers the rounding
  // of a cell's edge), each vertex that no piece uses by its cell. Rings, and pieces with a vertex where no
  // tile is (beyond the job's cells `all`, or in a tile without points: tile 0 counts those vertices), are
  // always inserted.
  LineIndex(const LineArrangement& lines, const TileJob& job, const TileGrid& g, const CellBox& all);
  bool empty() const { return lines_ == nullptr || lines_->empty(); }

  // The pieces and vertices a TIN of the loaded cells inserts (triangulate()'s choice).
  LineChoice choose(const CellSet& loaded) const;

  // Whether something `chosen` left out, indexed at cell (gx, gy), changes the triangle abc in the TIN of
  // all lines: a vertex in its circumcircle (or on it) that `hidden` does not hide, or a piece that meets it.
  bool breaks(std::int64_t gx, std::int64_t gy, const LineChoice& chosen, const Vec3& a, const Vec3& b, const Vec3& c,
              const std::function<bool(const Vec3&)>& hidden) const;

 private:
  struct CellHash {
    std::size_t operator()(const std::pair<std::int64_t, std::int64_t>& k) const {
      return std::hash<std::int64_t>()(k.first * 0x9E3779B97F4A7C15ull ^ k.second);
    }
  };
  static constexpr std::uint32_t kVertex = 0x80000000u;  // an entry naming a vertex, not a piece
  const LineArrangement* lines_ = nullptr;
  std::unordered_map<std::pair<std::int64_t, std::int64_t>, std::vector<std::uint32_t>, CellHash> cells_;  // (gx, gy)
  std::vector<std::uint32_t> always_;
};

}  // namespace tinopt
