// Contours at 1 m of a 1 M-triangle hilly TIN (about 100 m of relief), and writing them (and the TIN's
// triangles) as OGR layers. Run: build/bench/tinopt_bench --benchmark_filter='Contour|Write'
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "contour/contour.h"
#include "contour/contour_simplify.h"
#include "triangulate/delaunay.h"
#include "core/rng.h"
#include "io/vector_writer.h"

namespace {

// 500 k random points (one per square metre) under smooth hills: about 1 M triangles.
const tinopt::Tin& hilly_tin() {
  static const tinopt::Tin tin = [] {
    tinopt::Rng rng(7);
    const std::size_t n = 500'000;
    const double side = std::sqrt(static_cast<double>(n));
    std::vector<tinopt::Vec3> p(n);
    for (auto& v : p) {
      const double x = rng.uniform(0, side), y = rng.uniform(0, side);
      const double z = 50 + 30 * std::sin(x / 110) * std::cos(y / 130) + 15 * std::sin(x / 37 + y / 53) +
                       5 * std::cos(x / 11 - y / 17);
      v = {500000 + x, 5400000 + y, z};
    }
    return tinopt::triangulate(std::move(p)).tin;
  }();
  return tin;
}

std::vector<double> levels_1m(const tinopt::Tin& tin) {
  double lo = INFINITY, hi = -INFINITY;
  for (const auto& v : tin.vertices) lo = std::min(lo, v.z), hi = std::max(hi, v.z);
  tinopt::ContourLevels spec;
  spec.interval = 1;
  return tinopt::contour_levels(lo, hi, spec);
}

const std::vector<tinopt::ContourLine>& hilly_contours() {
  static const std::vector<tinopt::ContourLine> lines = tinopt::contour(hilly_tin(), levels_1m(hilly_tin()));
  return lines;
}

void Contour(benchmark::State& state) {
  const tinopt::Tin& tin = hilly_tin();
  const std::vector<double> levels = levels_1m(tin);
  std::size_t lines = 0, points = 0;
  for (auto _ : state) {
    const auto out = tinopt::contour(tin, levels, {}, static_cast<int>(state.range(0)));
    lines = out.size();
    points = 0;
    for (const auto& l : out) points += l.points.size();
  }
  state.counters["triangles"] = static_cast<double>(tin.triangles.size());
  state.counters["levels"] = static_cast<double>(levels.size());
  state.counters["lines"] = static_cast<double>(lines);
  state.counters["points"] = static_cast<double>(points);
}

void ContourSimplify(benchmark::State& state) {
  const auto& lines = hilly_contours();
  std::size_t points = 0;
  for (auto _ : state) {
    const auto out = tinopt::simplify_contours(lines, 0.5);
    points = 0;
    for (const auto& l : out) points += l.points.size();
  }
  state.counters["points_after"] = static_cast<double>(points);
}

std::string bench_path(const std::string& ext) {
  return (std::filesystem::temp_directory_path() / ("tinopt-bench-" + std::to_string(getpid()) + ext)).string();
}

void remove_outputs(const std::string& path) {
  const std::filesystem::path p(path);
  for (const char* e : {".shp", ".shx", ".dbf", ".prj", ".cpg", ".gpkg", ".fgb"})
    std::filesystem::remove(std::filesystem::path(p).replace_extension(e));
}

void WriteContours(benchmark::State& state, const std::string& ext) {
  const auto& lines = hilly_contours();
  const std::string path = bench_path(ext);
  tinopt::ContourWriteOptions o;
  o.vector.overwrite = true;
  o.vector.crs = "EPSG:25832";
  for (auto _ : state) tinopt::write_contours(lines, path, o);
  state.counters["lines"] = static_cast<double>(lines.size());
  remove_outputs(path);
}

void WriteTinPolygons(benchmark::State& state, const std::string& ext) {
  const tinopt::Tin& tin = hilly_tin();
  const std::string path = bench_path(ext);
  for (auto _ : state) tinopt::write_tin_polygons(tin, path, {.driver = "", .crs = "EPSG:25832", .overwrite = true});
  state.counters["triangles"] = static_cast<double>(tin.triangles.size());
  remove_outputs(path);
}

BENCHMARK(Contour)->Arg(1)->Arg(2)->Unit(benchmark::kSecond)->Iterations(3);
BENCHMARK(ContourSimplify)->Unit(benchmark::kSecond)->Iterations(1);
BENCHMARK_CAPTURE(WriteContours, gpkg, std::string(".gpkg"))->Unit(benchmark::kSecond)->Iterations(1);
BENCHMARK_CAPTURE(WriteContours, shp, std::string(".shp"))->Unit(benchmark::kSecond)->Iterations(1);
BENCHMARK_CAPTURE(WriteTinPolygons, gpkg, std::string(".gpkg"))->Unit(benchmark::kSecond)->Iterations(1);
BENCHMARK_CAPTURE(WriteTinPolygons, fgb, std::string(".fgb"))->Unit(benchmark::kSecond)->Iterations(1);

}  // namespace
