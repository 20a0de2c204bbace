// The global grid of a tiled job (pipeline/tiles.h): tiles of side L from origin 0, each cut into
// kTileCells x kTileCells cells. Every boundary is the one expression double(k) * L (tiles) or
// x0(col) + j * cell (cells), so every process puts a point on the same side of it.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>

#include "pipeline/tiles.h"

namespace tinopt {

struct TileKey {
  std::int64_t col = 0, row = 0;
  friend bool operator<(const TileKey& a, const TileKey& b) { return a.row != b.row ? a.row < b.row : a.col < b.col; }
  friend bool operator==(const TileKey&, const TileKey&) = default;
};

inline std::string part_name(const TileKey& k) { return "part_" + std::to_string(k.col) + "_" + std::to_string(k.row) + ".bin"; }

struct TileGrid {
  double size = 0, cell = 0;
  explicit TileGrid(double tile_size) : size(tile_size), cell(tile_size / kTileCells) {}

  double x0(std::int64_t col) const { return static_cast<double>(col) * size; }
  double y0(std::int64_t row) const { return static_cast<double>(row) * size; }
  // The k with x0(k) <= v < x0(k + 1).
  std::int64_t index(double v) const {
    auto k = static_cast<std::int64_t>(std::floor(v / size));
    while (v < x0(k)) --k;
    while (v >= x0(k + 1)) ++k;
    return k;
  }
  TileKey tile_of(double x, double y) const { return {index(x), index(y)}; }
  // The cell j (0 .. kTileCells - 1) of v in the tile that starts at `start`.
  int cell_index(double v, double start) const {
    int j = std::clamp(static_cast<int>(std::floor((v - start) / cell)), 0, kTileCells - 1);
    while (j > 0 && v < start + j * cell) --j;
    while (j < kTileCells - 1 && v >= start + (j + 1) * cell) ++j;
    return j;
  }
  int cell_in_tile(const TileKey& k, double x, double y) const {
    return cell_index(y, y0(k.row)) * kTileCells + cell_index(x, x0(k.col));
  }
};

}  // namespace tinopt
