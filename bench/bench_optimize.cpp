// Optimiser speed on road terrains of 100 k to 10 M triangles (the road of testdata/, scaled up).
//   build/bench/tinopt_bench --benchmark_filter='Greedy|Anneal'
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <string>

#include "triangulate/delaunay.h"
#include "optimize/optimize.h"
#include "terrains.h"

namespace {

// A road terrain with about `faces` triangles: the extent grows with the count (spacing ~3 m) up to
// 2200 m, where the analytic terrain's hill and embankments are still well formed; beyond, denser.
const tinopt::Tin& road_tin(std::size_t faces) {
  static std::size_t cached_faces = 0;
  static tinopt::Tin tin;
  if (cached_faces != faces) {
    tinopt::terrains::RoadParams p;
    const double side = std::min(2200.0, std::sqrt(static_cast<double>(faces) / 2 * 9.0));
    p.size_x = p.size_y = side;
    p.offset = 0;
    tinopt::terrains::SampleParams s = tinopt::terrains::kRoadSampling;
    s.n_random = faces / 2;
    s.boundary_spacing = 50;
    tin = tinopt::triangulate(tinopt::terrains::sample_road(p, s)).tin;
    cached_faces = faces;
  }
  return tin;
}

// kB from /proc/self/status ("VmRSS:", "VmHWM:").
double status_kb(const char* field) {
  std::ifstream in("/proc/self/status");
  for (std::string line; std::getline(in, line);)
    if (line.rfind(field, 0) == 0) return std::stod(line.substr(std::strlen(field)));
  return 0;
}

// Writing 5 to clear_refs resets the peak (VmHWM) to the current RSS, so the optimiser's own peak shows.
void reset_peak() { std::ofstream("/proc/self/clear_refs") << "5"; }

void run(benchmark::State& state, tinopt::Strategy strategy, tinopt::Schedule schedule) {
  const tinopt::Tin& input = road_tin(static_cast<std::size_t>(state.range(0)));
  tinopt::OptimizeReport r;
  double extra_kb = 0;
  for (auto _ : state) {
    state.PauseTiming();
    tinopt::Tin tin = input;
    reset_peak();
    const double before = status_kb("VmRSS:");
    state.ResumeTiming();
    tinopt::OptimizeOptions o;
    o.strategy = strategy;
    o.schedule = schedule;
    r = tinopt::optimize(tin, o);
    extra_kb = status_kb("VmHWM:") - before;
  }
  state.counters["faces"] = static_cast<double>(input.triangles.size());
  state.counters["levels"] = r.levels;
  state.counters["attempts"] = static_cast<double>(r.attempts);
  state.counters["swaps"] = static_cast<double>(r.swaps);
  state.counters["attempts_per_s"] = static_cast<double>(r.attempts) / r.seconds;
  state.counters["F_ratio"] = r.energy_after / r.energy_before;
  state.counters["optimizer_bytes_per_face"] = extra_kb * 1024 / static_cast<double>(input.triangles.size());
}

void Greedy(benchmark::State& s) { run(s, tinopt::Strategy::Greedy, tinopt::Schedule::Adaptive); }
void AnnealAdaptive(benchmark::State& s) { run(s, tinopt::Strategy::Anneal, tinopt::Schedule::Adaptive); }
void AnnealPaper(benchmark::State& s) { run(s, tinopt::Strategy::Anneal, tinopt::Schedule::Paper); }

BENCHMARK(Greedy)->Arg(100'000)->Arg(1'000'000)->Arg(10'000'000)->Unit(benchmark::kSecond)->Iterations(1);
BENCHMARK(AnnealAdaptive)->Arg(100'000)->Arg(1'000'000)->Arg(10'000'000)->Unit(benchmark::kSecond)->Iterations(1);
BENCHMARK(AnnealPaper)->Arg(100'000)->Arg(1'000'000)->Unit(benchmark::kSecond)->Iterations(1);

}  // namespace
