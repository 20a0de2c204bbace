#include "optimize/pilot.h"

#include <algorithm>
#include <chrono>
#include <numeric>

#include "core/energy.h"
#include "core/fork_join.h"
#include "core/rng.h"

namespace tinopt {

namespace {

// F^c at gamma of the edges inside triangles [lo, hi), for ranking the runs only.
double run_energy(const Tin& tin, std::size_t lo, std::size_t hi, double gamma, std::vector<Vec3>& normals) {
  normals.resize(hi - lo);
  for (std::size_t t = lo; t < hi; ++t) {
    const Triangle& c = tin.triangles[t];
    normals[t - lo] = triangle_normal(tin, c[0], c[1], c[2]);
  }
  double f = 0;
  for (std::size_t t = lo; t < hi; ++t)
    for (Index i = 0; i < 3; ++i) {
      const Index n = tin.neighbours[t][i];
      if (n == kNone || static_cast<std::size_t>(n) <= t || static_cast<std::size_t>(n) >= hi) continue;
      const Triangle& c = tin.triangles[t];
      f += edge_energy(EnergyKind::Cosine, gamma, edge_length(tin, c[next3(i)], c[prev3(i)]), normals[t - lo],
                       normals[n - lo]);
    }
  return f;
}

// Triangles [lo, hi) as a TIN of their own: the vertices they use, in order, and the neighbours among them.
// `used` returns the window's vertices by their index in `tin`.
Tin window_tin(const Tin& tin, std::size_t lo, std::size_t hi, std::vector<Index>& used) {
  used.clear();
  for (std::size_t t = lo; t < hi; ++t) used.insert(used.end(), tin.triangles[t].begin(), tin.triangles[t].end());
  std::sort(used.begin(), used.end());
  used.erase(std::unique(used.begin(), used.end()), used.end());
  Tin w;
  w.vertices.reserve(used.size());
  for (Index v : used) w.vertices.push_back(tin.vertices[v]);
  auto local = [&](Index v) { return static_cast<Index>(std::lower_bound(used.begin(), used.end(), v) - used.begin()); };
  w.triangles.reserve(hi - lo);
  w.neighbours.reserve(hi - lo);
  for (std::size_t t = lo; t < hi; ++t) {
    Triangle c = tin.triangles[t], n = tin.neighbours[t];
    for (Index i = 0; i < 3; ++i) {
      c[i] = local(c[i]);
      const bool inside = n[i] != kNone && static_cast<std::size_t>(n[i]) >= lo && static_cast<std::size_t>(n[i]) < hi;
      n[i] = inside ? static_cast<Index>(n[i] - lo) : kNone;
    }
    w.triangles.push_back(c);
    w.neighbours.push_back(n);
  }
  return w;
}

}  // namespace

bool wants_pilot(const OptimizeOptions& o, std::size_t triangles) {
  return o.strategy == Strategy::Anneal && automatic_start(o) &&
         triangles >= kPilotMinTriangles && effective_chains(o, triangles) == 1;
}

PilotStart pilot_choice(const PilotReport& p) {
  const double keep = 1 - kPilotMargin;
  const bool anneal_pays = std::min(p.energy_hot, p.energy_cold) < keep * p.energy_greedy ||
                           p.energy_spread_cold < keep * p.energy_spread_greedy;
  if (!anneal_pays) return PilotStart::Greedy;
  return p.energy_hot < keep * p.energy_cold ? PilotStart::Hot : PilotStart::Cold;
}

PilotReport run_pilot(const Tin& tin, const std::vector<Index>& old_vertex, const OptimizeOptions& o) {
  const auto start = std::chrono::steady_clock::now();
  const std::size_t triangles = tin.triangles.size();
  const std::size_t width = std::clamp(triangles / kPilotRuns, kPilotWindowMin, kPilotWindowMax);
  const std::size_t runs = triangles / width;
  // Rank the runs by their energy, two threads over the runs; the highest first, ties by position.
  std::vector<double> energy(runs);
  for_halves(runs, [&](std::size_t a, std::size_t b) {
    std::vector<Vec3> normals;
    for (std::size_t r = a; r < b; ++r) energy[r] = run_energy(tin, r * width, (r + 1) * width, o.energy.gamma, normals);
  }, o.threads);
  std::vector<std::size_t> order(runs);
  std::iota(order.begin(), order.end(), std::size_t{0});
  const std::size_t windows = std::min<std::size_t>(kPilotWindows, runs);
  std::partial_sort(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(windows), order.end(),
                    [&](std::size_t a, std::size_t b) { return energy[a] != energy[b] ? energy[a] > energy[b] : a < b; });
  // Then as many runs spread evenly along the curve, away from the roughest: what the rest of the TIN is like
  // (only where there are runs enough to keep the two kinds apart; always above kPilotMinTriangles).
  std::vector<std::size_t> window_run(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(windows));
  for (std::size_t k = 0; k < windows && runs >= 4 * windows; ++k) {
    std::size_t r = (2 * k + 1) * runs / (2 * windows);
    while (std::find(window_run.begin(), window_run.end(), r) != window_run.end()) r = (r + 1) % runs;
    window_run.push_back(r);
  }
  std::vector<std::uint64_t> locked;
  for (const auto& [a, b] : o.locked_edges) locked.push_back(undirected_edge_key(a, b));
  std::sort(locked.begin(), locked.end());

  // Each window's hot and cold chains run one after the other, and the windows are shared out over the
  // threads. A hot chain takes about twice a cold one's time, so one window's two chains side by side
  // would leave a thread idle for much of it. A window's chains do not depend on the thread count.
  // The windows' options: the run's, without its locked edges (each window gets its own below).
  OptimizeOptions base = o;
  std::vector<std::array<Index, 2>>().swap(base.locked_edges);  // not just emptied: `= {}` keeps the copy's capacity
  base.chains = 2;  // chain 0 starts hot, chain 1 cold (chain_start)
  base.hot_factor = kPilotHotStart;  // the start the whole TIN gets if hot wins
  base.threads = 1;
  const std::size_t all = window_run.size();
  std::vector<OptimizeReport> reports(all);
  std::vector<double> greedy_energy(all);
  const bool split = o.threads >= 2 && all > 1;
  in_halves(split, [&](int half) {
    std::vector<Index> used;
    for (std::size_t k = split ? static_cast<std::size_t>(half) : 0; k < all; k += split ? 2 : 1) {
      const std::size_t lo = window_run[k] * width;
      Tin w = window_tin(tin, lo, lo + width, used);
      OptimizeOptions po = base;
      if (k >= windows) po.chains = 1;  // a spread window: the cold chain only (chain_start)
      std::uint64_t x = o.seed ^ (0x9e3779b97f4a7c15ull * (k + 1));
      po.seed = Rng::splitmix64(x);
      for (std::size_t t = 0; t < w.triangles.size() && !locked.empty(); ++t)
        for (Index i = 0; i < 3; ++i) {
          const Index a = w.triangles[t][next3(i)], b = w.triangles[t][prev3(i)];
          if (a < b && std::binary_search(locked.begin(), locked.end(),
                                          undirected_edge_key(old_vertex[used[a]], old_vertex[used[b]])))
            po.locked_edges.push_back({a, b});
        }
      Tin settled = w;  // greedy descent from the same window
      reports[k] = optimize(w, po);
      po.strategy = Strategy::Greedy;  // with the same locked edges
      greedy_energy[k] = optimize(settled, po).energy_after;
    }
  });
  PilotReport p;
  p.windows = static_cast<int>(windows);
  p.spread = static_cast<int>(all - windows);
  p.triangles = all * width;
  for (std::size_t k = 0; k < windows; ++k) {
    p.energy_hot += reports[k].chain_energy.at(0);
    p.energy_cold += reports[k].chain_energy.at(1);
    p.energy_greedy += greedy_energy[k];
  }
  for (std::size_t k = windows; k < all; ++k) {
    p.energy_spread_cold += reports[k].chain_energy.at(0);
    p.energy_spread_greedy += greedy_energy[k];
  }
  p.start = pilot_choice(p);
  p.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return p;
}

}  // namespace tinopt
