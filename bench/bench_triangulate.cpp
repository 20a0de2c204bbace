// Triangulation speed: tinopt::triangulate against CGAL's own range insertion of the same points.
// Run one size alone to read its peak memory, e.g.
//   build/bench/tinopt_bench --benchmark_filter='Triangulate/10000000'
#include <benchmark/benchmark.h>
#include <sys/resource.h>

#include <CGAL/Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "triangulate/delaunay.h"

namespace {

std::vector<tinopt::Vec3> random_points(std::size_t n) {
  std::uint64_t s = 42;
  auto next = [&] {
    std::uint64_t z = (s += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return static_cast<double>((z ^ (z >> 31)) >> 11) * 0x1.0p-53;
  };
  std::vector<tinopt::Vec3> p(n);
  const double side = std::sqrt(static_cast<double>(n));  // ~1 point per square metre
  for (auto& v : p) v = {500000 + side * next(), 5400000 + side * next(), 100 * next()};
  return p;
}

double peak_rss_mb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_maxrss) / 1024.0;
}

void Triangulate(benchmark::State& state) {
  const auto pts = random_points(static_cast<std::size_t>(state.range(0)));
  double insert = 0, convert = 0;
  for (auto _ : state) {
    state.PauseTiming();
    std::vector<tinopt::Vec3> copy = pts;  // moved in, as the CLI does
    state.ResumeTiming();
    auto r = tinopt::triangulate(std::move(copy));
    insert += r.seconds_insert;
    convert += r.seconds_convert;
    benchmark::DoNotOptimize(r.tin.triangles.data());
  }
  state.counters["insert_s"] = insert / static_cast<double>(state.iterations());
  state.counters["convert_s"] = convert / static_cast<double>(state.iterations());
  state.counters["convert_share"] = convert / insert;
  state.counters["peak_rss_MB"] = peak_rss_mb();
  state.counters["bytes_per_point"] = peak_rss_mb() * 1024 * 1024 / static_cast<double>(state.range(0));
  state.SetItemsProcessed(state.iterations() * state.range(0));
}

// Breaklines across the points of random_points(n): `lines` wavy 3D polylines of `vertices` each,
// spread over the square from its west side to its east side.
tinopt::Constraints wavy_breaklines(std::size_t n, std::size_t lines, std::size_t vertices) {
  const double side = std::sqrt(static_cast<double>(n));
  tinopt::Constraints c;
  for (std::size_t k = 0; k < lines; ++k) {
    tinopt::ConstraintLine line;
    const double y0 = side * (static_cast<double>(k) + 0.5) / static_cast<double>(lines);
    for (std::size_t i = 0; i < vertices; ++i) {
      const double t = static_cast<double>(i) / static_cast<double>(vertices - 1);
      // Amplitude a quarter of the line spacing: lines never cross; 3D, so nothing is draped.
      const double y = y0 + 0.25 * side / static_cast<double>(lines) * std::sin(12 * t + static_cast<double>(k));
      line.points.push_back({500000 + side * (0.001 + 0.998 * t), 5400000 + y, 50 + 10 * t});
    }
    line.where = "breakline " + std::to_string(k);
    c.breaklines.push_back(std::move(line));
  }
  return c;
}

// The constrained Delaunay TIN of the same points with 10 k breakline vertices (100 lines of 100), and the
// unconstrained TIN in the same process for the ratio (issue: at most twice the time).
void TriangulateWithBreaklines(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  const auto pts = random_points(n);
  const tinopt::Constraints c = wavy_breaklines(n, 100, 100);
  double constrained = 0, plain = 0;
  std::size_t edges = 0;
  for (auto _ : state) {
    state.PauseTiming();
    std::vector<tinopt::Vec3> a = pts, b = pts;
    state.ResumeTiming();
    const auto t0 = std::chrono::steady_clock::now();
    auto r = tinopt::triangulate(std::move(a), c);
    const auto t1 = std::chrono::steady_clock::now();
    state.PauseTiming();
    auto u = tinopt::triangulate(std::move(b));
    const auto t2 = std::chrono::steady_clock::now();
    state.ResumeTiming();
    constrained += std::chrono::duration<double>(t1 - t0).count();
    plain += std::chrono::duration<double>(t2 - t1).count();
    edges = r.constrained_edges.size();
    benchmark::DoNotOptimize(r.tin.triangles.data());
    benchmark::DoNotOptimize(u.tin.triangles.data());
  }
  const double it = static_cast<double>(state.iterations());
  state.counters["constrained_s"] = constrained / it;
  state.counters["unconstrained_s"] = plain / it;
  state.counters["ratio"] = constrained / plain;
  state.counters["constrained_edges"] = static_cast<double>(edges);
  state.counters["peak_rss_MB"] = peak_rss_mb();
}

// The reference: CGAL's range insertion with vertex indices, nothing else.
void CgalRangeInsert(benchmark::State& state) {
  using K = CGAL::Exact_predicates_inexact_constructions_kernel;
  using Vb = CGAL::Triangulation_vertex_base_with_info_2<std::uint32_t, K>;
  using Dt = CGAL::Delaunay_triangulation_2<K, CGAL::Triangulation_data_structure_2<Vb>>;
  const auto pts = random_points(static_cast<std::size_t>(state.range(0)));
  for (auto _ : state) {
    std::vector<std::pair<K::Point_2, std::uint32_t>> in;
    in.reserve(pts.size());
    for (std::size_t i = 0; i < pts.size(); ++i) in.emplace_back(K::Point_2(pts[i].x, pts[i].y), i);
    Dt dt;
    dt.insert(in.begin(), in.end());
    benchmark::DoNotOptimize(dt.number_of_faces());
  }
  state.counters["peak_rss_MB"] = peak_rss_mb();
  state.SetItemsProcessed(state.iterations() * state.range(0));
}

BENCHMARK(Triangulate)->Arg(1'000'000)->Arg(10'000'000)->Unit(benchmark::kSecond)->Iterations(1);
BENCHMARK(TriangulateWithBreaklines)->Arg(1'000'000)->Unit(benchmark::kSecond)->Iterations(1);
BENCHMARK(CgalRangeInsert)->Arg(1'000'000)->Arg(10'000'000)->Unit(benchmark::kSecond)->Iterations(1);

}  // namespace
