#include "anneal.h"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace tinopt {
namespace {

// Per-edge cache of the last evaluation: most attempts at low temperature then cost a lookup.
enum Code : std::uint8_t { kStale = 0, kAllowed = 1, kTie = 2, kRejected = 3 /* + Rejection */ };

struct EvalCache {
  std::vector<std::uint8_t> code;
  std::vector<double> delta;
  explicit EvalCache(std::size_t edges) : code(edges, kStale), delta(edges, 0) {}
};

// Visiting order for one sweep: blocks of nearby edge ids in random order, shuffled within each block,
// so a sweep is random yet walks memory a block at a time.
class SweepOrder {
 public:
  static constexpr std::size_t kBlock = 2048;
  explicit SweepOrder(std::size_t edges) : order_(edges), blocks_((edges + kBlock - 1) / kBlock) {
    std::iota(order_.begin(), order_.end(), Index{0});
    std::iota(blocks_.begin(), blocks_.end(), std::uint32_t{0});
  }
  template <class F>
  void sweep(Rng& rng, F&& visit) {
    shuffle(blocks_.data(), blocks_.size(), rng);
    for (std::uint32_t b : blocks_) {
      const std::size_t lo = b * kBlock, n = std::min(kBlock, order_.size() - lo);
      shuffle(order_.data() + lo, n, rng);
      for (std::size_t k = 0; k < n; ++k) visit(order_[lo + k]);
    }
  }

 private:
  template <class T>
  static void shuffle(T* a, std::size_t n, Rng& rng) {
    for (std::size_t i = n; i > 1; --i) std::swap(a[i - 1], a[rng.below(static_cast<std::uint32_t>(i))]);
  }
  std::vector<Index> order_;
  std::vector<std::uint32_t> blocks_;
};

}  // namespace

double initial_temperature(const OptMesh& m, const OptimizeOptions& o, double floor) {
  double most_negative = 0;
  std::vector<double> uphill;
  for (Index e = 0; e < static_cast<Index>(m.edges()); ++e) {
    const SwapEval ev = evaluate_swap(m, e);
    if (!ev.allowed() || is_tie(ev, floor)) continue;
    most_negative = std::min(most_negative, ev.delta);
    if (ev.delta > 0 && o.schedule == Schedule::Adaptive) uphill.push_back(ev.delta);
  }
  const double factor = effective_t0_factor(o);
  // Paper: nothing lowers F, nothing to do. Adaptive: uphill moves can still lead out of a local minimum.
  if (o.schedule == Schedule::Paper || uphill.empty()) return -factor * most_negative;
  // Adaptive: with factor 1 a typical (median) uphill swap is accepted with probability 1/4 at first;
  // a median does not grow with the number of edges as the paper's minimum does.
  std::nth_element(uphill.begin(), uphill.begin() + uphill.size() / 2, uphill.end());
  return factor * uphill[uphill.size() / 2] / (2 * std::log(2.0));
}

AnnealResult anneal(OptMesh& m, const OptimizeOptions& o, double floor, SwapCounters& counters,
                    std::vector<LevelLog>& log, const LevelFn& on_level) {
  AnnealResult result;
  result.t0 = initial_temperature(m, o, floor);
  if (result.t0 <= 0) return result;
  Rng rng(o.seed);
  EvalCache cache(m.edges());
  SweepOrder order(m.edges());
  double energy = cached_energy(m);
  std::vector<double> level_energy{energy};

  double temperature = result.t0;
  for (int level = 0;; ++level) {
    if (level >= o.max_levels) {
      result.max_levels_hit = true;
      break;
    }
    LevelLog entry{level, temperature, 0, 0, 0};
    bool quiet_sweep = false;
    const int sweeps = effective_sweeps_per_level(o);
    for (int sweep = 0; sweep < sweeps; ++sweep) {
      std::size_t swaps = 0;
      order.sweep(rng, [&](Index e) {
        ++entry.attempts;
        ++counters.attempts;
        SwapEval ev;
        bool fresh = false;
        if (cache.code[e] == kStale) {
          ev = evaluate_swap(m, e);
          fresh = true;
          cache.code[e] = !ev.allowed()       ? static_cast<std::uint8_t>(kRejected + static_cast<int>(ev.rejection))
                          : is_tie(ev, floor) ? std::uint8_t{kTie}
                                              : std::uint8_t{kAllowed};
          cache.delta[e] = ev.delta;
        }
        if (cache.code[e] != kAllowed) {
          if (cache.code[e] >= kRejected) ++counters.rejected[cache.code[e] - kRejected];
          return;
        }
        const double d = cache.delta[e];
        // exp(-40) < 1e-17: such a swap would never be accepted, so skip the random number.
        if (d > 0 && (d >= 40 * temperature || rng.uniform() >= std::exp(-d / temperature))) return;
        if (!fresh) ev = evaluate_swap(m, e);  // a cache hit has only the delta; apply needs the rest
        apply_swap(m, e, ev);
        energy += ev.delta;
        if (counters.trace) counters.trace->push_back(ev.delta);
        ++swaps;
        for_each_affected_edge(m, ev.quad.t, ev.quad.n, [&](Index a) { cache.code[a] = kStale; });
      });
      entry.swaps += swaps;
      if (swaps == 0) {
        quiet_sweep = true;
        break;
      }
    }
    counters.swaps += entry.swaps;
    entry.energy = energy;
    log.push_back(entry);
    level_energy.push_back(energy);
    result.levels = level + 1;
    if (on_level) on_level(entry);
    if (quiet_sweep) break;  // a whole sweep without a swap: frozen
    if (o.schedule == Schedule::Adaptive && level + 1 >= o.calm_levels) {
      // Calm: F moved less than rel_tol over the last calm_levels levels (and is not rising).
      const double then = level_energy[level_energy.size() - 1 - o.calm_levels];
      if (std::fabs(then - energy) <= o.rel_tol * std::fabs(then)) break;
    }
    temperature *= o.cooling;
  }
  return result;
}

}  // namespace tinopt
