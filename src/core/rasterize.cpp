#include "core/rasterize.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/number_list.h"
#include "core/tin_sample.h"

namespace tinopt {

namespace {

// Pixels across `extent`: a whole number when the extent is one up to rounding, else the next one up.
double pixels_across(double extent, double res) {
  const double n = extent / res;
  const double r = std::round(n);
  return std::abs(n - r) <= 1e-9 * std::max(1.0, r) ? r : std::ceil(n);
}

}  // namespace

RasterGrid raster_grid(double xmin, double ymin, double xmax, double ymax, double res, std::uint64_t max_pixels) {
  if (!(res > 0) || !std::isfinite(res)) throw Error("raster resolution must be a positive number, not " + format_number(res));
  if (!std::isfinite(xmin) || !std::isfinite(ymin) || !std::isfinite(xmax) || !std::isfinite(ymax) || !(xmax > xmin) ||
      !(ymax > ymin))
    throw Error("raster bounds " + format_number(xmin) + "," + format_number(ymin) + "," + format_number(xmax) + "," + format_number(ymax) +
                " are empty (need xmin < xmax and ymin < ymax)");
  const double w = pixels_across(xmax - xmin, res), h = pixels_across(ymax - ymin, res);
  if (w * h > static_cast<double>(max_pixels)) {
    // The smallest resolution whose raster fits, rounded up to two significant digits.
    const double need = std::sqrt((xmax - xmin) * (ymax - ymin) / static_cast<double>(max_pixels));
    const double scale = std::pow(10.0, std::floor(std::log10(need)) - 1);
    throw Error("a raster of " + format_number(w) + " x " + format_number(h) + " pixels at resolution " + format_number(res) +
                " is too large (limit " + std::to_string(max_pixels) + " pixels); use a resolution of " +
                format_number(std::ceil(need / scale * 1.0001) * scale) + " or more");
  }
  RasterGrid g;
  g.xmin = xmin;
  g.ymax = ymax;
  g.res = res;
  g.width = static_cast<std::size_t>(w);
  g.height = static_cast<std::size_t>(h);
  return g;
}

RasterGrid raster_grid_for(const Tin& tin, double res, std::uint64_t max_pixels) {
  if (tin.vertices.empty()) throw Error("cannot rasterise an empty TIN");
  if (!(res > 0) || !std::isfinite(res)) throw Error("raster resolution must be a positive number, not " + format_number(res));
  double x0 = INFINITY, y0 = INFINITY, x1 = -INFINITY, y1 = -INFINITY;
  for (const Vec3& v : tin.vertices) {
    x0 = std::min(x0, v.x);
    x1 = std::max(x1, v.x);
    y0 = std::min(y0, v.y);
    y1 = std::max(y1, v.y);
  }
  double xmin = std::floor(x0 / res) * res, xmax = std::ceil(x1 / res) * res;
  double ymin = std::floor(y0 / res) * res, ymax = std::ceil(y1 / res) * res;
  if (xmax <= xmin) xmax = xmin + res;
  if (ymax <= ymin) ymax = ymin + res;
  return raster_grid(xmin, ymin, xmax, ymax, res, max_pixels);
}

RasterSummary rasterize(const Tin& tin, const RasterGrid& r, float nodata, std::size_t band_rows,
                        const RasterBandFn& sink, const ProgressFn& progress) {
  RasterSummary summary;
  summary.pixels = static_cast<std::uint64_t>(r.width) * r.height;
  if (r.width == 0 || r.height == 0) return summary;
  band_rows = std::clamp<std::size_t>(band_rows, 1, r.height);
  const Grid g{.x0 = r.xmin + 0.5 * r.res, .y0 = r.ymax - 0.5 * r.res, .dx = r.res, .dy = -r.res, .nx = r.width, .ny = r.height};
  const std::size_t bands = (r.height + band_rows - 1) / band_rows;

  // Triangles by band, in a flat array (counting sort): most triangles fall in one band.
  std::vector<std::size_t> start(bands + 1, 0);
  std::vector<RowSpan> spans(tin.triangles.size());
  for (std::size_t t = 0; t < tin.triangles.size(); ++t) {
    const RowSpan s = spans[t] = triangle_rows(tin, static_cast<Index>(t), g);
    if (s.first > s.last) continue;
    for (std::size_t b = static_cast<std::size_t>(s.first) / band_rows; b <= static_cast<std::size_t>(s.last) / band_rows; ++b)
      ++start[b + 1];
  }
  for (std::size_t b = 0; b < bands; ++b) start[b + 1] += start[b];
  std::vector<Index> members(start[bands]);
  {
    std::vector<std::size_t> fill(start.begin(), start.end() - 1);
    for (std::size_t t = 0; t < tin.triangles.size(); ++t) {
      const RowSpan s = spans[t];
      if (s.first > s.last) continue;
      for (std::size_t b = static_cast<std::size_t>(s.first) / band_rows; b <= static_cast<std::size_t>(s.last) / band_rows; ++b)
        members[fill[b]++] = static_cast<Index>(t);
    }
  }
  std::vector<RowSpan>().swap(spans);  // freed before the bands' values (`= {}` would keep its capacity)

  const bool nan_nodata = std::isnan(nodata);
  std::vector<float> values(band_rows * r.width);
  for (std::size_t b = 0; b < bands; ++b) {
    const std::size_t row0 = b * band_rows, rows = std::min(band_rows, r.height - row0);
    const std::size_t n = rows * r.width;
    std::fill_n(values.begin(), n, nodata);
    sample_rows(tin, g, std::span<const Index>(members.data() + start[b], start[b + 1] - start[b]), row0, rows, values.data());
    for (std::size_t k = 0; k < n; ++k)
      summary.pixels_with_data += nan_nodata ? !std::isnan(values[k]) : values[k] != nodata;
    sink(row0, rows, values.data());
    if (progress) progress(static_cast<double>(row0 + rows) / static_cast<double>(r.height));
  }
  return summary;
}

}  // namespace tinopt
