// Float32 single-band GeoTIFF, written in bands of rows through GDAL: tiled 256 x 256, DEFLATE with the
// floating-point predictor, BigTIFF when the size calls for it. The file appears at its path only on
// commit() (it is built under a temporary name in the same folder).
#pragma once
#include <array>
#include <cstddef>
#include <memory>
#include <string>

namespace tinopt {

// The extensions a GeoTIFF output may have (lower case).
inline constexpr std::array<const char*, 2> kGeoTiffExtensions{".tif", ".tiff"};
// Throws Error naming the path unless it ends in one of them (any case).
void check_geotiff_path(const std::string& path);

struct GeoTiffOptions {
  std::string crs;       // WKT (or any CRS text GDAL takes, e.g. "EPSG:25832"); empty = none
  double nodata = -9999;  // the band's nodata value
  bool overwrite = false;
};

class GeoTiffWriter {
 public:
  // geotransform as GDAL's: {x origin, pixel width, 0, y origin, 0, -pixel height} for north-up.
  // Throws Error naming the path when the output exists (without overwrite) or cannot be created.
  GeoTiffWriter(const std::string& path, std::size_t width, std::size_t height, const std::array<double, 6>& geotransform,
                const GeoTiffOptions& options);
  ~GeoTiffWriter();  // without commit(): closes and removes the temporary file
  GeoTiffWriter(const GeoTiffWriter&) = delete;
  GeoTiffWriter& operator=(const GeoTiffWriter&) = delete;

  // Rows [row0, row0 + rows), rows * width values, row by row.
  void write_rows(std::size_t row0, std::size_t rows, const float* values);
  void commit();  // flushes, closes and moves the file into place; throws Error on failure

  static constexpr std::size_t kTile = 256;  // write in bands of this many rows for the best speed

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace tinopt
