// Rendering speed on a 1 M-triangle TIN at 1024 px: hillshade alone, contours alone (computed once,
// outside the timing), both together as `tinopt render --contours` draws them, and the difference map.
//   build/bench/tinopt_bench --benchmark_filter='Render'
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdint>
#include <vector>

#include "contour/contour.h"
#include "contour/contour_interval.h"
#include "triangulate/delaunay.h"
#include "render/render.h"
#include "core/tin_stats.h"

namespace {

// 500 k points on a rolling surface with a crease (|.|), ~1 point per square metre: ~1 M triangles.
const tinopt::Tin& big_tin() {
  static const tinopt::Tin tin = [] {
    std::uint64_t s = 7;
    auto next = [&] {
      std::uint64_t z = (s += 0x9e3779b97f4a7c15ull);
      z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
      z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
      return static_cast<double>((z ^ (z >> 31)) >> 11) * 0x1.0p-53;
    };
    const std::size_t n = 500'000;
    const double side = std::sqrt(static_cast<double>(n));
    std::vector<tinopt::Vec3> p(n);
    for (auto& v : p) {
      const double x = side * next(), y = side * next();
      v = {500000 + x, 5400000 + y,
           100 + 20 * std::sin(x / 90) * std::cos(y / 130) + 0.05 * std::abs(x - 0.6 * y - 100) + 0.3 * next()};
    }
    return tinopt::triangulate(std::move(p)).tin;
  }();
  return tin;
}

const std::vector<tinopt::ContourLine>& big_contours() {
  static const std::vector<tinopt::ContourLine> lines = [] {
    const tinopt::TinStats s = tinopt::compute_stats(big_tin());
    tinopt::ContourLevels spec;
    spec.interval = tinopt::auto_contour_interval(s.min.z, s.max.z);
    return tinopt::contour(big_tin(), tinopt::contour_levels(s.min.z, s.max.z, spec));
  }();
  return lines;
}

void report(benchmark::State& state) {
  state.counters["triangles"] = static_cast<double>(big_tin().triangles.size());
}

void RenderHillshade(benchmark::State& state) {
  const tinopt::Tin& tin = big_tin();
  tinopt::MapOptions o;
  o.size_px = 1024;
  for (auto _ : state) benchmark::DoNotOptimize(tinopt::render_map_png(tin, {}, o).size());
  report(state);
}

void RenderContours(benchmark::State& state) {
  const tinopt::Tin& tin = big_tin();
  const auto& lines = big_contours();
  tinopt::MapOptions o;
  o.size_px = 1024;
  o.hillshade = false;
  for (auto _ : state) benchmark::DoNotOptimize(tinopt::render_map_png(tin, lines, o).size());
  report(state);
  std::size_t points = 0;
  for (const auto& c : lines) points += c.points.size();
  state.counters["contour_points"] = static_cast<double>(points);
}

// What `tinopt render --contours` does after reading: contour(), then hillshade and contours drawn.
void RenderHillshadeAndContours(benchmark::State& state) {
  const tinopt::Tin& tin = big_tin();
  tinopt::MapOptions o;
  o.size_px = 1024;
  for (auto _ : state) {
    const tinopt::TinStats s = tinopt::compute_stats(tin);
    tinopt::ContourLevels spec;
    spec.interval = tinopt::auto_contour_interval(s.min.z, s.max.z);
    o.index_interval = 5 * spec.interval;
    const auto lines = tinopt::contour(tin, tinopt::contour_levels(s.min.z, s.max.z, spec));
    benchmark::DoNotOptimize(tinopt::render_map_png(tin, lines, o).size());
  }
  report(state);
}

void RenderDifference(benchmark::State& state) {
  const tinopt::Tin& tin = big_tin();
  tinopt::DifferenceOptions o;
  o.size_px = 1024;
  for (auto _ : state) benchmark::DoNotOptimize(tinopt::render_difference_png(tin, tin, o).size());
  report(state);
}

BENCHMARK(RenderHillshade)->Unit(benchmark::kSecond)->Iterations(3);
BENCHMARK(RenderContours)->Unit(benchmark::kSecond)->Iterations(3);
BENCHMARK(RenderHillshadeAndContours)->Unit(benchmark::kSecond)->Iterations(3);
BENCHMARK(RenderDifference)->Unit(benchmark::kSecond)->Iterations(3);

}  // namespace
