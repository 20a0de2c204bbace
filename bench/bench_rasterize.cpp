// Rasterising and LandXML I/O of a 1 M-triangle TIN (500 k random points over 1 km², a smooth terrain).
//   build/bench/tinopt_bench --benchmark_filter='Rasterize|SampleGrid|LandXml'
#include <benchmark/benchmark.h>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include "triangulate/delaunay.h"
#include "io/geotiff_writer.h"
#include "core/rasterize.h"
#include "core/rng.h"
#include "io/tin_io.h"
#include "core/tin_sample.h"

namespace {

const tinopt::Tin& terrain() {
  static const tinopt::Tin tin = [] {
    tinopt::Rng rng(17);
    std::vector<tinopt::Vec3> p(500'000);
    for (auto& v : p) {
      const double x = rng.uniform(0, 1000), y = rng.uniform(0, 1000);
      v = {500000 + x, 5400000 + y, 300 + 40 * std::sin(x / 90) * std::cos(y / 130) + 0.05 * x};
    }
    return tinopt::triangulate(std::move(p)).tin;
  }();
  return tin;
}

std::string scratch(const char* name) {
  return (std::filesystem::temp_directory_path() / (std::string("tinopt-bench-") + std::to_string(getpid()) + name)).string();
}

// The scan conversion as it was before bands: every node of each triangle's bounding box, two divisions.
std::vector<double> sample_grid_bbox(const tinopt::Tin& tin, const tinopt::Grid& g) {
  std::vector<double> z(g.nx * g.ny, std::numeric_limits<double>::quiet_NaN());
  for (const tinopt::Triangle& tri : tin.triangles) {
    const tinopt::Vec3 &a = tin.vertices[tri[0]], &b = tin.vertices[tri[1]], &c = tin.vertices[tri[2]];
    const double bx = b.x - a.x, by = b.y - a.y, cx = c.x - a.x, cy = c.y - a.y;
    const double det = bx * cy - by * cx;
    if (det == 0) continue;
    const long i0 = std::max(0L, static_cast<long>(std::ceil((std::min({a.x, b.x, c.x}) - g.x0) / g.dx)));
    const long i1 = std::min(static_cast<long>(g.nx) - 1, static_cast<long>(std::floor((std::max({a.x, b.x, c.x}) - g.x0) / g.dx)));
    const long j0 = std::max(0L, static_cast<long>(std::ceil((std::min({a.y, b.y, c.y}) - g.y0) / g.dy)));
    const long j1 = std::min(static_cast<long>(g.ny) - 1, static_cast<long>(std::floor((std::max({a.y, b.y, c.y}) - g.y0) / g.dy)));
    for (long j = j0; j <= j1; ++j) {
      const double py = g.y0 + static_cast<double>(j) * g.dy - a.y;
      for (long i = i0; i <= i1; ++i) {
        const double px = g.x0 + static_cast<double>(i) * g.dx - a.x;
        const double u = (px * cy - py * cx) / det, v = (bx * py - by * px) / det;
        if (u < -1e-12 || v < -1e-12 || u + v > 1 + 1e-12) continue;
        z[static_cast<std::size_t>(j) * g.nx + static_cast<std::size_t>(i)] = a.z + u * (b.z - a.z) + v * (c.z - a.z);
      }
    }
  }
  return z;
}

// Range argument: pixel size in centimetres (100 = 1 m: 1 M pixels; 25: 16 M pixels).
tinopt::Grid grid_for(double res) {
  return {.x0 = 500000 + res / 2, .y0 = 5400000 + res / 2, .dx = res, .dy = res,
          .nx = static_cast<std::size_t>(1000 / res), .ny = static_cast<std::size_t>(1000 / res)};
}

void SampleGrid(benchmark::State& state) {
  const auto& tin = terrain();
  const tinopt::Grid g = grid_for(static_cast<double>(state.range(0)) / 100);
  for (auto _ : state) benchmark::DoNotOptimize(tinopt::sample_grid(tin, g).data());
  state.counters["triangles"] = static_cast<double>(tin.triangles.size());
  state.counters["pixels"] = static_cast<double>(g.nx * g.ny);
}

void SampleGridBboxReference(benchmark::State& state) {
  const auto& tin = terrain();
  const tinopt::Grid g = grid_for(static_cast<double>(state.range(0)) / 100);
  for (auto _ : state) benchmark::DoNotOptimize(sample_grid_bbox(tin, g).data());
}

// Banded rasterisation into float rows, no file.
void Rasterize(benchmark::State& state) {
  const auto& tin = terrain();
  const tinopt::RasterGrid g = tinopt::raster_grid_for(tin, static_cast<double>(state.range(0)) / 100);
  double sum = 0;
  for (auto _ : state)
    tinopt::rasterize(tin, g, -9999, 256, [&](std::size_t, std::size_t, const float* v) { sum += v[0]; });
  benchmark::DoNotOptimize(sum);
  state.counters["pixels"] = static_cast<double>(g.width * g.height);
}

// What `tinopt rasterize` does after reading: rasterise and write the compressed GeoTIFF.
void RasterizeGeoTiff(benchmark::State& state) {
  const auto& tin = terrain();
  const tinopt::RasterGrid g = tinopt::raster_grid_for(tin, static_cast<double>(state.range(0)) / 100);
  const std::string path = scratch(".tif");
  for (auto _ : state) {
    tinopt::GeoTiffWriter w(path, g.width, g.height, g.geotransform(), {.crs = "EPSG:25832", .nodata = -9999, .overwrite = true});
    tinopt::rasterize(tin, g, -9999, tinopt::GeoTiffWriter::kTile,
                      [&](std::size_t row0, std::size_t rows, const float* v) { w.write_rows(row0, rows, v); });
    w.commit();
  }
  state.counters["MB"] = static_cast<double>(std::filesystem::file_size(path)) / 1e6;
  std::filesystem::remove(path);
}

void LandXmlWrite(benchmark::State& state) {
  const auto& tin = terrain();
  const std::string path = scratch(".xml");
  for (auto _ : state) tinopt::write_tin(tin, path, {.overwrite = true});
  state.counters["MB"] = static_cast<double>(std::filesystem::file_size(path)) / 1e6;
  state.counters["triangles"] = static_cast<double>(tin.triangles.size());
  std::filesystem::remove(path);
}

void LandXmlRead(benchmark::State& state) {
  const auto& tin = terrain();
  const std::string path = scratch(".xml");
  tinopt::write_tin(tin, path, {.overwrite = true});
  for (auto _ : state) benchmark::DoNotOptimize(tinopt::read_tin(path).triangles.data());
  std::filesystem::remove(path);
}

BENCHMARK(SampleGrid)->Arg(100)->Arg(25)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK(SampleGridBboxReference)->Arg(100)->Arg(25)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK(Rasterize)->Arg(100)->Arg(25)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK(RasterizeGeoTiff)->Arg(100)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK(LandXmlWrite)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK(LandXmlRead)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace
