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

namespace {

// The regions one temperature level sweeps: the whole TIN, or (large TINs, two threads) two halves whose
// border moves by the golden ratio of the triangle count every level, so no edge stays on it for long.
// The result depends on the number of regions, not on timing.
class Regions {
 public:
  Regions(const OptMesh& m, const OptimizeOptions& o, const SwapCounters& counters)
      : two_(o.threads >= 2 && m.edges() >= kParallelEdges && !counters.trace) {
    if (two_) return;
    split_.edges[0].resize(m.edges());
    std::iota(split_.edges[0].begin(), split_.edges[0].end(), Index{0});
  }
  int count() const { return two_ ? 2 : 1; }
  bool two() const { return two_; }

  // Moves the border for `level` (two regions only).
  void place(const OptMesh& m, int level) {
    if (!two_) return;
    const double nt = static_cast<double>(m.tin->triangles.size());
    split_in_two(m, static_cast<std::size_t>(std::fmod(level * 0.6180339887498949, 1.0) * nt), split_);
  }
  std::vector<Index>& edges(int region) { return split_.edges[region]; }
  const std::uint8_t* owner() const { return two_ ? split_.owner.data() : nullptr; }

 private:
  bool two_;
  Split split_;
};

// One temperature level: every region's sweeps, the regions on two threads at once. A level's random
// numbers depend only on (seed, level, region).
void run_level(OptMesh& m, const OptimizeOptions& o, double floor, Regions& regions, int level, double temperature,
               EvalCache& cache, std::vector<double>* trace, RegionLevel (&parts)[2]) {
  regions.place(m, level);
  const int sweeps = effective_sweeps_per_level(o);
  in_halves(regions.two(), [&](int r) {
    const Rng rng(o.seed ^ (0x9e3779b97f4a7c15ull * static_cast<std::uint64_t>(2 * level + r + 1)));
    parts[r] = sweep_region(m, regions.edges(r), regions.owner(), static_cast<std::uint8_t>(r), temperature, sweeps,
                            floor, rng, cache, regions.two() ? nullptr : trace);
  });
}

// Adds what the regions did in one level to the counters and to F; the level's log entry.
LevelLog tally(int level, double temperature, const RegionLevel* parts, int regions, SwapCounters& counters,
               double& energy) {
  LevelLog entry{level, temperature, 0, 0, 0};
  for (int r = 0; r < regions; ++r) {
    counters.add(parts[r].counters);
    entry.attempts += parts[r].counters.attempts;
    entry.swaps += parts[r].counters.swaps;
    energy += parts[r].delta;
  }
  entry.energy = energy;
  return entry;
}

// The stopping rule after a level, given F before the first level and after each one: frozen (some sweep
// of every region made no swap), or, adaptive schedule, calm (F moved less than rel_tol over the last
// calm_levels levels).
bool finished(const OptimizeOptions& o, const RegionLevel* parts, int regions, const std::vector<double>& level_energy) {
  bool quiet = true;
  for (int r = 0; r < regions; ++r) quiet = quiet && parts[r].quiet;
  if (quiet) return true;
  const std::size_t levels = level_energy.size() - 1;
  if (o.schedule != Schedule::Adaptive || levels < static_cast<std::size_t>(o.calm_levels)) return false;
  const double then = level_energy[levels - o.calm_levels], now = level_energy.back();
  return std::fabs(then - now) <= o.rel_tol * std::fabs(then);
}

}  // namespace

AnnealResult anneal(OptMesh& m, const OptimizeOptions& o, double floor, SwapCounters& counters,
                    std::vector<LevelLog>& log, const LevelFn& on_level) {
  AnnealResult result;
  result.t0 = initial_temperature(m, o, floor);
  if (result.t0 <= 0) return result;
  EvalCache cache(m.edges());
  Regions regions(m, o, counters);
  result.regions = regions.count();
  double energy = cached_energy(m);
  std::vector<double> level_energy{energy};
  double temperature = result.t0;
  for (int level = 0;; ++level) {
    if (level >= o.max_levels) {
      result.max_levels_hit = true;
      break;
    }
    RegionLevel parts[2];
    run_level(m, o, floor, regions, level, temperature, cache, counters.trace, parts);
    const LevelLog entry = tally(level, temperature, parts, result.regions, counters, energy);
    log.push_back(entry);
    level_energy.push_back(energy);
    result.levels = level + 1;
    if (on_level) on_level(entry);
    if (finished(o, parts, result.regions, level_energy)) break;
    temperature *= o.cooling;
  }
  return result;
}

}  // namespace tinopt
