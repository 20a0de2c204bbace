// Quality benchmark: vertical RMSE of optimised TINs against the analytic ground truth of several
// terrains, for several strategies and schedules. Prints a Markdown table (docs/optimizer.md quotes it).
// Annealing is a random search: its rows give the run with the median near-crease RMSE of seeds 1-3
// (TINOPT_QUALITY_SEEDS), or on the smooth terrains, which have no creases, the median RMSE everywhere.
//   build/bench/tinopt_quality [CONFIG [TERRAIN [DIR]]]   substrings of the configuration and terrain names
//   to run; with DIR, the TIN of each run is also written there as PLY (to look at with `tinopt render`).
//   The large sets (lidar-like, and a town of roofs; one annealing chain each) run only when TERRAIN
//   contains "large".
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <string>
#include <vector>

#include "triangulate/delaunay.h"
#include "optimize/optimize.h"
#include "terrains.h"
#include "io/tin_io.h"
#include "core/tin_sample.h"
#include "core/validate.h"

namespace {

using namespace tinopt;

struct Case {
  std::string name;
  std::vector<Vec3> points;
  std::function<double(double, double)> truth;
  std::function<double(double, double)> crease_distance;  // empty for smooth terrains
  terrains::Extent extent;
};

// Density of the lidar-like sets: 0.5 points per m², 20 000 on the 200 m squares, 7 200 on the roof's 120 m.
constexpr double kLidarDensity = 0.5;

struct Errors {
  double all = 0, near = 0, far = 0;  // mm: everywhere, within 2 m of a crease, farther
};

// "road sparse anneal paper c g4 1" -> "road-sparse-anneal-paper-c-g4-1"
std::string file_stem(std::string s) {
  for (char& ch : s)
    if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '-';
  return s;
}

Errors rmse(const Tin& tin, const Case& c) {
  const double step = 0.25;
  Grid g{c.extent.x0 + step / 2, c.extent.y0 + step / 2, step, step,
         static_cast<std::size_t>((c.extent.x1 - c.extent.x0) / step) - 1,
         static_cast<std::size_t>((c.extent.y1 - c.extent.y0) / step) - 1};
  const std::vector<double> z = sample_grid(tin, g);
  double s[3] = {0, 0, 0};
  std::size_t n[3] = {0, 0, 0};
  for (std::size_t j = 0; j < g.ny; ++j)
    for (std::size_t i = 0; i < g.nx; ++i) {
      const double v = z[j * g.nx + i];
      if (std::isnan(v)) continue;
      const double x = g.x0 + static_cast<double>(i) * g.dx, y = g.y0 + static_cast<double>(j) * g.dy;
      const double d = v - c.truth(x, y);
      s[0] += d * d, ++n[0];
      if (!c.crease_distance) continue;
      const int k = c.crease_distance(x, y) < 2 ? 1 : 2;
      s[k] += d * d, ++n[k];
    }
  auto r = [&](int k) { return n[k] ? 1000 * std::sqrt(s[k] / static_cast<double>(n[k])) : 0.0; };
  return {r(0), r(1), r(2)};
}

Case road_case(const std::string& name, double z_scale, std::size_t n_random) {
  terrains::RoadParams p;
  p.z_scale = z_scale;
  terrains::SampleParams s = terrains::kRoadSampling;
  s.n_random = n_random;
  return {name, terrains::sample_road(p, s), [p](double x, double y) { return terrains::road_height(p, x, y); },
          [p](double x, double y) { return terrains::distance_to_crease(p, x, y); }, terrains::extent(p)};
}

// The road of `make_testdata --road N` (bench/run_stages.sh): the testdata road's density and crease
// points over a larger square.
Case big_road_case(const std::string& name, std::size_t n) {
  const terrains::BigRoad big = terrains::big_road(n);
  const terrains::RoadParams p = big.road;
  return {name, terrains::sample_road(p, big.sampling), [p](double x, double y) { return terrains::road_height(p, x, y); },
          [p](double x, double y) { return terrains::distance_to_crease(p, x, y); }, terrains::extent(p)};
}

// The roof with equal half sides: a square pyramid.
terrains::RoofParams pyramid() {
  terrains::RoofParams p;
  p.half_length = p.half_width;
  return p;
}

Case roof_case(const std::string& name, std::size_t n_random, const terrains::RoofParams& p = {}) {
  terrains::SampleParams s = terrains::kRoofSampling;
  s.n_random = n_random;
  return {name, terrains::sample_roof(p, s), [p](double x, double y) { return terrains::roof_height(p, x, y); },
          [p](double x, double y) { return terrains::distance_to_crease(p, x, y); }, terrains::extent(p)};
}

// A town of n x n testdata roofs (terrains::sample_town): broad planar facets sampled sparsely, in a TIN
// large enough (n = 10: 265 k triangles) to anneal one chain.
Case town_case(const std::string& name, int n) {
  const terrains::RoofParams p;
  return {name, terrains::sample_town(p, n),
          [p, n](double x, double y) { return terrains::roof_height(terrains::town_cell(p, n, x, y), x, y); },
          [p, n](double x, double y) { return terrains::distance_to_crease(terrains::town_cell(p, n, x, y), x, y); },
          terrains::town_extent(p, n)};
}

// A lidar-like sampling (no crease points, see terrains.h) of a terrain with creases.
// `points` 0: kLidarDensity.
template <class Params, class Height>
Case lidar_case(const std::string& name, const Params& p, Height height, terrains::LidarPattern pattern,
                std::size_t points = 0) {
  const auto truth = [p, height](double x, double y) { return height(p, x, y); };
  const terrains::Extent e = terrains::extent(p);
  if (points == 0) points = static_cast<std::size_t>(kLidarDensity * (e.x1 - e.x0) * (e.y1 - e.y0));
  return {name, terrains::sample_lidar(e, points, pattern, 11, truth), truth,
          [p](double x, double y) { return terrains::distance_to_crease(p, x, y); }, terrains::extent(p)};
}

// The eight lidar-like sets: road, gentle road, terraces and pyramid, each random and jittered.
std::vector<Case> lidar_cases() {
  terrains::RoadParams gentle;
  gentle.z_scale = 0.1;
  std::vector<Case> out;
  for (const auto pattern : {terrains::LidarPattern::Random, terrains::LidarPattern::Jittered}) {
    const std::string how = pattern == terrains::LidarPattern::Random ? ", lidar random" : ", lidar jittered";
    out.push_back(lidar_case("road" + how, terrains::RoadParams{}, terrains::road_height, pattern));
    out.push_back(lidar_case("gentle road" + how, gentle, terrains::road_height, pattern));
    out.push_back(lidar_case("terraces" + how, terrains::TerraceParams{}, terrains::terrace_height, pattern));
    out.push_back(lidar_case("pyramid" + how, pyramid(), terrains::roof_height, pattern));
  }
  return out;
}

// Four of the same terrains sampled ten times as densely or more (220 k points, 440 k triangles), and the
// town of roofs: TINs the default anneals as one chain, whose start the pilot chooses. They take minutes,
// so they run only when TERRAIN asks for them ("large").
std::vector<Case> large_cases() {
  constexpr std::size_t kPoints = 220'000;
  const auto random = terrains::LidarPattern::Random, jittered = terrains::LidarPattern::Jittered;
  return {lidar_case("road, lidar random, large", terrains::RoadParams{}, terrains::road_height, random, kPoints),
          lidar_case("road, lidar jittered, large", terrains::RoadParams{}, terrains::road_height, jittered, kPoints),
          lidar_case("terraces, lidar random, large", terrains::TerraceParams{}, terrains::terrace_height, random, kPoints),
          lidar_case("pyramid, lidar random, large", pyramid(), terrains::roof_height, random, kPoints),
          town_case("town of 10 x 10 testdata roofs, large", 10),
          big_road_case("road (testdata density, crease points), large", kPoints)};
}

// The hillside without the road: a smooth surface, sampled at random or on a DEM-like grid.
Case hill_case(const std::string& name, bool grid) {
  const terrains::RoadParams p;
  return {name, terrains::sample_hill(p, grid), [p](double x, double y) { return terrains::hill_height(p, x, y); },
          {}, terrains::extent(p)};
}

struct Config {
  std::string name;
  Strategy strategy;
  EnergyParams energy;
  Schedule schedule = Schedule::Adaptive;
  double t0_factor = 0;  // 0: the schedule's default
  int sweeps = 0;
  int chains = 0;                                   // 0: automatic (4 on these small TINs)
  double min_thickness = SwapRules{}.min_thickness;  // 0: the paper's rules only
};

}  // namespace

int main(int argc, char** argv) {
  const char* filter = argc > 1 ? argv[1] : "";
  const char* terrain_filter = argc > 2 ? argv[2] : "";
  const std::string dump_dir = argc > 3 ? argv[3] : "";
  const char* seeds_env = std::getenv("TINOPT_QUALITY_SEEDS");  // annealing seeds per row (default 3)
  const std::uint64_t anneal_seeds = seeds_env ? std::max(1, std::atoi(seeds_env)) : 3;
  std::vector<Case> cases = {
      road_case("road (testdata)", 1.0, 4500),   road_case("road dense", 1.0, 15000),
      road_case("road sparse", 1.0, 1500),       road_case("gentle road dense", 0.1, 15000),
      roof_case("roof (testdata)", 1200),        roof_case("roof dense", 4000),
      hill_case("smooth hill, random", false),   hill_case("smooth hill, 4 m grid", true),
  };
  cases.push_back(roof_case("pyramid (crease points)", terrains::kRoofSampling.n_random, pyramid()));
  cases.push_back(town_case("town of 3 x 3 testdata roofs", 3));
  cases.push_back(town_case("town of 5 x 5 testdata roofs", 5));
  for (Case& c : lidar_cases()) cases.push_back(std::move(c));
  if (std::strstr(terrain_filter, "large"))
    for (Case& c : large_cases()) cases.push_back(std::move(c));
  const EnergyParams c4{EnergyKind::Cosine, 4}, c1{EnergyKind::Cosine, 1}, curv{EnergyKind::Curvature, 1};
  std::vector<Config> configs = {
      {"delaunay", Strategy::None, c4},
      {"greedy c g4", Strategy::Greedy, c4},
      {"greedy curvature", Strategy::Greedy, curv},
      {"anneal paper c g1", Strategy::Anneal, c1, Schedule::Paper},
      {"anneal paper c g4", Strategy::Anneal, c4, Schedule::Paper},
      {"anneal adaptive c g1", Strategy::Anneal, c1},
      {"anneal adaptive c g4 (default)", Strategy::Anneal, c4},
      {"anneal adaptive c g4 t0x2 sw5", Strategy::Anneal, c4, Schedule::Adaptive, 2, 5},
      {"anneal adaptive c g4 t0x10", Strategy::Anneal, c4, Schedule::Adaptive, 10, 2},
      {"anneal adaptive c g4, 1 chain", Strategy::Anneal, c4, Schedule::Adaptive, 0, 0, 1},
      {"anneal adaptive c g4, 1 chain, thin allowed", Strategy::Anneal, c4, Schedule::Adaptive, 0, 0, 1, 0},
      {"greedy c g4, thin allowed", Strategy::Greedy, c4, Schedule::Adaptive, 0, 0, 0, 0},
  };
  std::printf("| terrain | configuration | RMSE all (mm) | near creases | elsewhere | best-worst seed (near; all when smooth) | F after / before | levels | seconds | valid |\n");
  std::printf("|---|---|---:|---:|---:|---|---:|---:|---:|---|\n");
  // Per configuration, over the lidar-like sets: log of near-crease RMSE / Delaunay's, and seconds.
  std::vector<double> log_ratio(configs.size(), 0), lidar_seconds(configs.size(), 0);
  std::vector<int> lidar_sets(configs.size(), 0);
  for (const Case& c : cases) {
    if (!std::strstr(c.name.c_str(), terrain_filter)) continue;
    const Tin delaunay = triangulate(c.points).tin;
    double delaunay_near = 0;
    for (std::size_t ki = 0; ki < configs.size(); ++ki) {
      const Config& k = configs[ki];
      if (k.name != "delaunay" && !std::strstr(k.name.c_str(), filter)) continue;
      struct Run {
        Errors e;
        OptimizeReport r;
        bool valid;
      };
      std::vector<Run> runs;
      for (std::uint64_t seed = 1; seed <= (k.strategy == Strategy::Anneal ? anneal_seeds : 1u); ++seed) {
        Tin tin = delaunay;
        OptimizeOptions o;
        o.strategy = k.strategy;
        o.energy = k.energy;
        o.schedule = k.schedule;
        o.t0_factor = k.t0_factor;
        o.sweeps_per_level = k.sweeps;
        o.chains = k.chains;
        o.rules.min_thickness = k.min_thickness;
        o.seed = seed;
        OptimizeReport r = optimize(tin, o);
        runs.push_back({rmse(tin, c), r, validate(tin).ok});
        if (!dump_dir.empty())
          write_tin(tin, dump_dir + "/" + file_stem(c.name + " " + k.name + " " + std::to_string(seed)) + ".ply");
      }
      // The median seed by near-crease RMSE, or on a smooth terrain (no creases: near is 0) by RMSE everywhere.
      const auto key = [&c](const Errors& e) { return c.crease_distance ? e.near : e.all; };
      std::sort(runs.begin(), runs.end(), [&key](const Run& a, const Run& b) { return key(a.e) < key(b.e); });
      const Errors& e = runs[runs.size() / 2].e;
      const OptimizeReport& r = runs[runs.size() / 2].r;
      const bool valid = std::all_of(runs.begin(), runs.end(), [](const Run& x) { return x.valid; });
      if (k.name == "delaunay") delaunay_near = e.near;
      if (c.name.find("lidar") != std::string::npos && delaunay_near > 0) {
        log_ratio[ki] += std::log(e.near / delaunay_near);
        lidar_seconds[ki] += r.seconds;
        ++lidar_sets[ki];
      }
      char spread[64] = "-";
      if (runs.size() > 1) std::snprintf(spread, sizeof spread, "%.3g-%.3g", key(runs.front().e), key(runs.back().e));
      std::printf("| %s | %s | %.2f | %s | %s | %s | %.3f | %d | %.2f | %s |\n", c.name.c_str(), k.name.c_str(), e.all,
                  c.crease_distance ? std::to_string(e.near).substr(0, 5).c_str() : "-",
                  c.crease_distance ? std::to_string(e.far).substr(0, 5).c_str() : "-", spread,
                  r.energy_before > 0 ? r.energy_after / r.energy_before : 1.0, r.levels, r.seconds,
                  valid ? "yes" : "NO");
      std::fflush(stdout);
    }
  }
  std::printf("\n| configuration | lidar-like sets | near-crease RMSE / Delaunay's (geometric mean) | seconds (sum of medians) |\n");
  std::printf("|---|---:|---:|---:|\n");
  for (std::size_t ki = 0; ki < configs.size(); ++ki)
    if (lidar_sets[ki] > 0)
      std::printf("| %s | %d | %.3f | %.1f |\n", configs[ki].name.c_str(), lidar_sets[ki],
                  std::exp(log_ratio[ki] / lidar_sets[ki]), lidar_seconds[ki]);
}
