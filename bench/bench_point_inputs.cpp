// Throughput of the GDAL raster reader on a 4000 x 4000 Float32 GeoTIFF (16 M pixels, 1 % nodata),
// whole and with --stride 4, and of the metric frame (lon/lat -> UTM and back).
#include <benchmark/benchmark.h>

#include <filesystem>
#include <string>
#include <vector>

#include <gdal_priv.h>
#include <ogr_spatialref.h>
#include <unistd.h>

#include "crs/metric_frame.h"
#include "io/raster_reader.h"

namespace {

constexpr int kSize = 4000;

// The GeoTIFF written once to a temp file, removed when the benchmark exits.
struct DemFile {
  std::string path = (std::filesystem::temp_directory_path() /
                      ("tinopt_bench_dem_" + std::to_string(::getpid()) + ".tif")).string();
  DemFile() {
    GDALAllRegister();
    GDALDataset* ds = GetGDALDriverManager()->GetDriverByName("GTiff")->Create(path.c_str(), kSize, kSize, 1,
                                                                                 GDT_Float32, nullptr);
    const double gt[6] = {500000, 1, 0, 5600000, 0, -1};
    ds->SetGeoTransform(const_cast<double*>(gt));
    OGRSpatialReference srs;
    srs.importFromEPSG(25832);
    ds->SetSpatialRef(&srs);
    GDALRasterBand* band = ds->GetRasterBand(1);
    band->SetNoDataValue(-9999);
    std::vector<float> row(kSize);
    for (int r = 0; r < kSize; ++r) {
      for (int c = 0; c < kSize; ++c) row[c] = (r * 7 + c * 13) % 100 == 0 ? -9999.f : 100.f + 0.01f * (r + c);
      if (band->RasterIO(GF_Write, 0, r, kSize, 1, row.data(), kSize, 1, GDT_Float32, 0, 0) != CE_None) break;
    }
    GDALClose(ds);
  }
  ~DemFile() { std::filesystem::remove(path); }
};

const std::string& dem_file() {
  static const DemFile file;
  return file.path;
}

void BM_RasterRead(benchmark::State& state) {
  const std::string& path = dem_file();
  tinopt::RasterReadOptions options;
  options.stride = static_cast<int>(state.range(0));
  std::size_t points = 0;
  for (auto _ : state) {
    const auto cloud = tinopt::read_raster_points(path, options);
    points = cloud.points.size();
    benchmark::DoNotOptimize(cloud.points.data());
  }
  state.counters["points"] = static_cast<double>(points);
  state.counters["points/s"] =
      benchmark::Counter(static_cast<double>(points) * state.iterations(), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_RasterRead)->Arg(1)->Arg(4)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_MetricFrameRoundTrip(benchmark::State& state) {
  std::vector<tinopt::Vec3> lonlat;
  lonlat.reserve(1'000'000);
  for (int i = 0; i < 1000; ++i)
    for (int j = 0; j < 1000; ++j) lonlat.push_back({9 + i * 1e-4, 48 + j * 1e-4, 0});
  const tinopt::MetricFrame f = tinopt::metric_frame_for(lonlat);
  std::vector<tinopt::Vec3> p = lonlat;
  for (auto _ : state) {
    tinopt::to_metric(f, p);
    tinopt::from_metric(f, p);
    benchmark::DoNotOptimize(p.data());
  }
  state.counters["points/s"] =
      benchmark::Counter(static_cast<double>(p.size()) * state.iterations(), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_MetricFrameRoundTrip)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
