#include "io/raster_reader.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <vector>

#include <gdal_priv.h>

#include "crs/crs.h"
#include "core/error.h"
#include "core/grid_outline.h"
#include "crs/gdal_util.h"

namespace tinopt {
namespace {

struct DatasetCloser {
  void operator()(GDALDataset* d) const { GDALClose(d); }
};
using DatasetPtr = std::unique_ptr<GDALDataset, DatasetCloser>;

// The outline of the valid nodes as rings of the cloud's points (which are the valid nodes in row order),
// and the isolated ones removed from the cloud.
void add_outline(const std::string& path, const std::vector<char>& valid, std::size_t w, std::size_t h,
                 PointCloud& cloud, RasterReadStats& st) {
  GridOutline g = grid_outline(valid, w, h);
  if (g.rings.empty()) return;  // no cell of three valid pixels: nothing to clip to, the hull it is
  // Point index of each node we need: one walk over the grid, counting valid nodes.
  std::vector<std::size_t> wanted = g.isolated;
  for (const auto& ring : g.rings) wanted.insert(wanted.end(), ring.begin(), ring.end());
  std::sort(wanted.begin(), wanted.end());
  wanted.erase(std::unique(wanted.begin(), wanted.end()), wanted.end());
  std::vector<std::size_t> point_of(wanted.size());
  std::size_t count = 0, j = 0;
  for (std::size_t v = 0; v < valid.size() && j < wanted.size(); count += valid[v] != 0, ++v)
    if (v == wanted[j]) point_of[j++] = count;
  auto point = [&](std::size_t v) { return point_of[static_cast<std::size_t>(std::lower_bound(wanted.begin(), wanted.end(), v) - wanted.begin())]; };
  for (std::size_t k = 0; k < g.rings.size(); ++k) {
    ConstraintLine ring;
    ring.where = path + ": outline of the valid pixels, ring " + std::to_string(k + 1);
    ring.points.reserve(g.rings[k].size());
    for (std::size_t v : g.rings[k]) ring.points.push_back(cloud.points[point(v)]);
    cloud.outline.push_back(std::move(ring));
  }
  st.outline_rings = g.rings.size();
  st.isolated = g.isolated.size();
  if (g.isolated.empty()) return;
  std::vector<char> drop(cloud.points.size(), 0);
  for (std::size_t v : g.isolated) drop[point(v)] = 1;
  std::size_t out = 0;
  for (std::size_t i = 0; i < cloud.points.size(); ++i)
    if (!drop[i]) cloud.points[out++] = cloud.points[i];
  cloud.points.resize(out);
}

}  // namespace

bool is_gdal_raster(const std::string& path) {
  gdal_register_once();
  GdalQuiet quiet;
  DatasetPtr ds(GDALDataset::Open(path.c_str(), GDAL_OF_RASTER | GDAL_OF_READONLY));
  return ds != nullptr && ds->GetRasterCount() > 0;
}

PointCloud read_raster_points(const std::string& path, const RasterReadOptions& options, RasterReadStats* stats,
                              const ProgressFn& progress) {
  gdal_register_once();
  GdalQuiet quiet;
  if (options.stride < 1) throw Error(path + ": --stride must be 1 or more, not " + std::to_string(options.stride));
  DatasetPtr ds(GDALDataset::Open(path.c_str(), GDAL_OF_RASTER | GDAL_OF_READONLY));
  if (!ds) throw Error(path + ": cannot open as a raster" + GdalQuiet::last_message());
  const int bands = ds->GetRasterCount();
  if (options.band < 1 || options.band > bands)
    throw Error(path + ": no band " + std::to_string(options.band) + " (the raster has " + std::to_string(bands) +
                " band" + (bands == 1 ? "" : "s") + ")");
  double gt[6];
  if (ds->GetGeoTransform(gt) != CE_None)
    throw Error(path + ": the raster has no geotransform (pixel coordinates only); georeference it first");
  GDALRasterBand* band = ds->GetRasterBand(options.band);
  const int w = ds->GetRasterXSize(), h = ds->GetRasterYSize(), k = options.stride;

  int has_nodata = 0;
  const double nodata = band->GetNoDataValue(&has_nodata);
  // Float32 data: compare in float, as GDAL does, so a nodata given with more digits than a float holds still matches.
  const bool float32 = band->GetRasterDataType() == GDT_Float32;
  const float nodata_f = static_cast<float>(nodata);
  int has_scale = 0, has_offset = 0;
  double scale = band->GetScale(&has_scale), offset = band->GetOffset(&has_offset);
  if (!has_scale) scale = 1;
  if (!has_offset) offset = 0;
  const int mask_flags = band->GetMaskFlags();
  GDALRasterBand* mask = (mask_flags & (GMF_ALL_VALID | GMF_NODATA)) ? nullptr : band->GetMaskBand();

  PointCloud cloud;
  if (const OGRSpatialReference* srs = ds->GetSpatialRef()) {
    char* wkt = nullptr;
    if (srs->exportToWkt(&wkt) == OGRERR_NONE && wkt) cloud.crs = crs_normalize(wkt);
    CPLFree(wkt);
  }
  const std::size_t out_w = (static_cast<std::size_t>(w) + k - 1) / k, out_h = (static_cast<std::size_t>(h) + k - 1) / k;
  cloud.points.reserve(out_w * out_h);

  // Chunks of whole block rows (or single rows when striding), about 8 MB of doubles each.
  int block_w = 0, block_h = 0;
  band->GetBlockSize(&block_w, &block_h);
  const int rows_per_chunk =
      k > 1 ? 1 : std::max(block_h, static_cast<int>(std::max<std::size_t>(1, (1u << 20) / std::max(1, w))) / block_h * block_h);
  std::vector<double> values;
  std::vector<GByte> valid;
  std::vector<char> node_valid(options.outline ? out_w * out_h : 0, 0);  // the strided grid's valid nodes
  RasterReadStats st;
  st.width = w, st.height = h;
  for (int row0 = 0; row0 < h; row0 += k * rows_per_chunk) {
    const int rows = k > 1 ? 1 : std::min(rows_per_chunk, h - row0);
    values.resize(static_cast<std::size_t>(w) * rows);
    if (band->RasterIO(GF_Read, 0, row0, w, rows, values.data(), w, rows, GDT_Float64, 0, 0) != CE_None)
      throw Error(path + ": cannot read rows " + std::to_string(row0) + ".." + std::to_string(row0 + rows - 1) +
                  GdalQuiet::last_message());
    if (mask) {
      valid.resize(values.size());
      if (mask->RasterIO(GF_Read, 0, row0, w, rows, valid.data(), w, rows, GDT_Byte, 0, 0) != CE_None)
        throw Error(path + ": cannot read the mask of rows " + std::to_string(row0) + ".." +
                    std::to_string(row0 + rows - 1) + GdalQuiet::last_message());
    }
    for (int r = 0; r < rows; ++r) {
      const double pr = row0 + r + 0.5;
      const double* line = values.data() + static_cast<std::size_t>(r) * w;
      for (int c = 0; c < w; c += k) {
        ++st.pixels;
        const double v = line[c];
        if (std::isnan(v) || (has_nodata && (float32 ? static_cast<float>(v) == nodata_f : v == nodata))) {
          ++st.nodata;
          continue;
        }
        if (mask && valid[static_cast<std::size_t>(r) * w + c] == 0) {
          ++st.masked;
          continue;
        }
        if (options.outline) node_valid[static_cast<std::size_t>((row0 + r) / k) * out_w + static_cast<std::size_t>(c / k)] = 1;
        const double pc = c + 0.5;
        cloud.points.push_back({gt[0] + pc * gt[1] + pr * gt[2], gt[3] + pc * gt[4] + pr * gt[5], v * scale + offset});
      }
    }
    if (progress) progress(std::min(1.0, static_cast<double>(row0 + k * rows) / h));
  }
  if (options.outline) add_outline(path, node_valid, out_w, out_h, cloud, st);
  if (stats) *stats = st;
  return cloud;
}

}  // namespace tinopt
