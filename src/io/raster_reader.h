// GDAL raster DEM -> points: one point per valid pixel centre.
//
// x, y come from the geotransform (rotated ones included) at the pixel centre (col + 0.5, row + 0.5);
// z = value * scale + offset of the band. Pixels equal to the band's nodata value, NaN, or masked out
// by a mask band (per-dataset masks, .msk, alpha) are skipped. The raster is read by chunks of rows,
// never whole. The CRS is the dataset's.
//
// With `outline` (the default) the cloud also carries the outline of the valid pixels in the raster's own
// grid (core/grid_outline.h): rings of pixel centres, holes around nodata, which the TIN is clipped to, so
// that its border follows the grid in any CRS (a lon/lat grid's straight border is curved in metres, and
// its convex hull there is a fan of slivers). Valid pixels in no triangle of the grid are dropped.
#pragma once
#include <cstddef>
#include <string>

#include "core/point_cloud.h"
#include "core/progress.h"

namespace tinopt {

struct RasterReadOptions {
  int band = 1;    // 1-based band number (--band)
  int stride = 1;  // keep every stride-th pixel in both directions, starting with the first (--stride)
  bool outline = true;  // clip to the valid pixels' outline; false: the TIN covers their convex hull (--hull)
};

struct RasterReadStats {
  int width = 0, height = 0;      // raster size in pixels
  std::size_t pixels = 0;         // pixels visited (after the stride)
  std::size_t nodata = 0;         // nodata or NaN
  std::size_t masked = 0;         // excluded by the mask band
  std::size_t isolated = 0;       // valid but in no triangle of the grid (single pixels, 1-pixel lines): dropped
  std::size_t outline_rings = 0;  // rings of the outline (outer rings and holes)
};

// Throws Error naming the file when GDAL cannot open it as a raster, the band does not exist, the stride
// is below 1, or the geotransform is missing (an image without georeferencing).
PointCloud read_raster_points(const std::string& path, const RasterReadOptions& options,
                              RasterReadStats* stats = nullptr, const ProgressFn& progress = {});

// True when GDAL can open the file as a raster (for files whose extension says nothing).
bool is_gdal_raster(const std::string& path);

}  // namespace tinopt
