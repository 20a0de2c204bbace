// A north-up raster of a TIN's surface, produced band of rows by band of rows so memory stays bounded.
//
// Conventions (GDAL's, pixel-is-area): pixel (i, j), column i from the west, row j from the north, covers
// [xmin + i res, xmin + (i+1) res] x [ymax - (j+1) res, ymax - j res] and holds the TIN's z at its centre
// (xmin + (i + 0.5) res, ymax - (j + 0.5) res), interpolated linearly in the triangle that holds it;
// pixels whose centre no triangle covers hold the nodata value.
#pragma once
#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>

#include "core/progress.h"
#include "core/tin.h"

namespace tinopt {

struct RasterGrid {
  double xmin = 0, ymax = 0, res = 1;
  std::size_t width = 0, height = 0;

  double xmax() const { return xmin + static_cast<double>(width) * res; }
  double ymin() const { return ymax - static_cast<double>(height) * res; }
  std::array<double, 6> geotransform() const { return {xmin, res, 0, ymax, 0, -res}; }
};

inline constexpr std::uint64_t kMaxRasterPixels = std::uint64_t{1} << 31;

// The raster over [xmin, xmax] x [ymin, ymax] at res: it starts at (xmin, ymax) and covers the bounds
// with whole pixels (an extent that is not a multiple of res grows east and south). Throws Error when
// res is not positive, the bounds are empty, or the raster has more than max_pixels pixels (the message
// gives the smallest res that fits).
RasterGrid raster_grid(double xmin, double ymin, double xmax, double ymax, double res,
                       std::uint64_t max_pixels = kMaxRasterPixels);

// The TIN's XY bounding box snapped outward to multiples of res (at least one pixel each way).
RasterGrid raster_grid_for(const Tin& tin, double res, std::uint64_t max_pixels = kMaxRasterPixels);

// Receives rows [row0, row0 + rows) as rows * width values, row by row, north first.
using RasterBandFn = std::function<void(std::size_t row0, std::size_t rows, const float* values)>;

struct RasterSummary {
  std::uint64_t pixels = 0, pixels_with_data = 0;
};

// Samples the TIN on the raster's pixel centres and hands the rows to `sink` in bands of band_rows rows,
// top to bottom (the last band may be shorter).
RasterSummary rasterize(const Tin& tin, const RasterGrid& grid, float nodata, std::size_t band_rows,
                        const RasterBandFn& sink, const ProgressFn& progress = {});

}  // namespace tinopt
