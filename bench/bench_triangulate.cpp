// Triangulation speed: tinopt::triangulate against CGAL's own range insertion of the same points.
// Run one size alone to read its peak memory, e.g.
//   build/bench/tinopt_bench --benchmark_filter='Triangulate/10000000'
#include <benchmark/benchmark.h>
#include <sys/resource.h>

#include <CGAL/Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <cstdint>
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
BENCHMARK(CgalRangeInsert)->Arg(1'000'000)->Arg(10'000'000)->Unit(benchmark::kSecond)->Iterations(1);

}  // namespace
