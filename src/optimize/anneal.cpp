#include "optimize/anneal.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <numeric>

#include "core/fork_join.h"
#include "optimize/regions.h"

namespace tinopt {
namespace {

// Per-edge cache of the last evaluation: most attempts at low temperature then cost a lookup.
enum Code : std::uint8_t { kStale = 0, kAllowed = 1, kTie = 2, kRejected = 3 /* + Rejection */ };

struct EvalCache {
  std::vector<std::uint8_t> code;  // accessed through atomic_ref: two regions may mark a border edge stale
  std::vector<double> delta;
  explicit EvalCache(std::size_t edges) : code(edges, kStale), delta(edges, 0) {}
  std::uint8_t get(Index e) { return std::atomic_ref<std::uint8_t>(code[e]).load(std::memory_order_relaxed); }
  void set(Index e, std::uint8_t c) { std::atomic_ref<std::uint8_t>(code[e]).store(c, std::memory_order_relaxed); }
};

template <class T>
void shuffle(T* a, std::size_t n, Rng& rng) {
  for (std::size_t i = n; i > 1; --i) std::swap(a[i - 1], a[rng.below(static_cast<std::uint32_t>(i))]);
}

// One sweep over `edges`: blocks of nearby edge ids in random order, shuffled within each block, so a
// sweep is random yet walks memory a block at a time (the TIN is in Hilbert order, see reorder.h).
template <class F>
void sweep(std::vector<Index>& edges, std::vector<std::uint32_t>& blocks, Rng& rng, F&& visit) {
  constexpr std::size_t kBlock = 2048;
  blocks.resize((edges.size() + kBlock - 1) / kBlock);
  std::iota(blocks.begin(), blocks.end(), std::uint32_t{0});
  shuffle(blocks.data(), blocks.size(), rng);
  for (std::uint32_t b : blocks) {
    const std::size_t lo = b * kBlock, n = std::min(kBlock, edges.size() - lo);
    shuffle(edges.data() + lo, n, rng);
    for (std::size_t k = 0; k < n; ++k) visit(edges[lo + k]);
  }
}

// What one region did in one temperature level.
struct RegionLevel {
  SwapCounters counters;
  double delta = 0;  // energy change
  bool quiet = false;  // some sweep made no swap
};

// The sweeps of one level over one region's edges. With `owner` set, only swaps whose four corners are
// owned by `region` are made: the region then reads and writes nothing another region touches.
RegionLevel sweep_region(OptMesh& m, std::vector<Index>& edges, const std::uint8_t* owner, std::uint8_t region,
                         double temperature, int sweeps, double floor, Rng rng, EvalCache& cache,
                         std::vector<double>* trace) {
  RegionLevel out;
  out.counters.trace = trace;
  std::vector<std::uint32_t> blocks;
  for (int k = 0; k < sweeps && !out.quiet; ++k) {
    std::size_t swaps = 0;
    sweep(edges, blocks, rng, [&](Index e) {
      ++out.counters.attempts;
      SwapEval ev;
      bool fresh = false;
      std::uint8_t code = cache.get(e);
      if (code == kStale) {
        ev = evaluate_swap(m, e);
        fresh = true;
        code = !ev.allowed()       ? static_cast<std::uint8_t>(kRejected + static_cast<int>(ev.rejection))
               : is_tie(ev, floor) ? std::uint8_t{kTie}
                                   : std::uint8_t{kAllowed};
        cache.set(e, code);
        cache.delta[e] = ev.delta;
      }
      if (code != kAllowed) {
        if (code >= kRejected) ++out.counters.rejected[code - kRejected];
        return;
      }
      const double d = cache.delta[e];
      // exp(-40) < 1e-17: such a swap would never be accepted, so skip the random number.
      if (d > 0 && (d >= 40 * temperature || rng.uniform() >= std::exp(-d / temperature))) return;
      if (!fresh) ev = evaluate_swap(m, e);  // a cache hit has only the delta; apply needs the rest
      if (owner && (owner[ev.quad.r] != region || owner[ev.quad.s] != region)) return;  // on the border
      apply_swap(m, e, ev);
      out.delta += ev.delta;
      if (out.counters.trace) out.counters.trace->push_back(ev.delta);
      ++swaps;
      for_each_affected_edge(m, ev.quad.t, ev.quad.n, [&](Index a) { cache.set(a, kStale); });
    });
    out.counters.swaps += swaps;
    out.quiet = swaps == 0;
  }
  return out;
}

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
  EvalCache cache(m.edges());
  // Two regions on two threads for large TINs; the result depends on the region count, not on timing.
  const bool two = o.threads >= 2 && m.edges() >= kParallelEdges && !counters.trace;
  result.regions = two ? 2 : 1;
  Split split;
  std::vector<Index>* edges = split.edges;
  if (!two) {
    edges[0].resize(m.edges());
    std::iota(edges[0].begin(), edges[0].end(), Index{0});
  }
  double energy = cached_energy(m);
  std::vector<double> level_energy{energy};
  const int sweeps = effective_sweeps_per_level(o);
  const std::size_t nt = m.tin->triangles.size();

  double temperature = result.t0;
  for (int level = 0;; ++level) {
    if (level >= o.max_levels) {
      result.max_levels_hit = true;
      break;
    }
    // A level's random numbers depend only on (seed, level, region).
    auto rng_for = [&](int region) {
      return Rng(o.seed ^ (0x9e3779b97f4a7c15ull * static_cast<std::uint64_t>(2 * level + region + 1)));
    };
    RegionLevel parts[2];
    // The split moves by the golden ratio each level, so no edge stays on the border for long.
    if (two)
      split_in_two(m, static_cast<std::size_t>(std::fmod(level * 0.6180339887498949, 1.0) * static_cast<double>(nt)),
                   split);
    const std::uint8_t* owner = two ? split.owner.data() : nullptr;
    in_halves(two, [&](int r) {
      parts[r] = sweep_region(m, edges[r], owner, static_cast<std::uint8_t>(r), temperature, sweeps, floor, rng_for(r),
                              cache, two ? nullptr : counters.trace);
    });
    LevelLog entry{level, temperature, 0, 0, 0};
    bool quiet = true;
    for (int r = 0; r < result.regions; ++r) {
      counters.add(parts[r].counters);
      entry.attempts += parts[r].counters.attempts;
      entry.swaps += parts[r].counters.swaps;
      energy += parts[r].delta;
      quiet = quiet && parts[r].quiet;
    }
    entry.energy = energy;
    log.push_back(entry);
    level_energy.push_back(energy);
    result.levels = level + 1;
    if (on_level) on_level(entry);
    if (quiet) break;  // a whole sweep without a swap (in every region): frozen
    if (o.schedule == Schedule::Adaptive && level + 1 >= o.calm_levels) {
      // Calm: F moved less than rel_tol over the last calm_levels levels.
      const double then = level_energy[level_energy.size() - 1 - o.calm_levels];
      if (std::fabs(then - energy) <= o.rel_tol * std::fabs(then)) break;
    }
    temperature *= o.cooling;
  }
  return result;
}

}  // namespace tinopt
