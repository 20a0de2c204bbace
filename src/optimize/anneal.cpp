#include "optimize/anneal.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <memory>
#include <numeric>

#include "core/fork_join.h"
#include "optimize/regions.h"

namespace tinopt {
namespace {

// Per-edge cache of the last evaluation: most attempts at low temperature then cost a lookup.
enum Code : std::uint8_t { kStale = 0, kAllowed = 1, kTie = 2, kRejected = 3 /* + Rejection */ };

// A cached rejection by a rule of the quad alone: valid while the quad stands.
constexpr bool keeps_while_quad_stands(std::uint8_t code) {
  return code >= kRejected && reads_only_the_quad(static_cast<Rejection>(code - kRejected));
}

// exp(-40) < 1e-17: a swap this far uphill is never accepted, so it is neither drawn nor visited.
constexpr double kHopeless = 40;

// Uphill changes below this fraction of their mean do not set the first temperature (initial_temperature).
constexpr double kNoiseUphill = 1e-3;

struct EvalCache {
  std::vector<std::uint8_t> code;  // accessed through atomic_ref: two regions may mark a border edge stale
  std::vector<double> delta;
  std::vector<std::uint8_t> stamp;  // the sweep that last listed or woke the edge (sweep_region)
  int next_stamp = 1;
  explicit EvalCache(std::size_t edges) : code(edges, kStale), delta(edges, 0), stamp(edges, 0) {}
  std::uint8_t get(Index e) { return std::atomic_ref<std::uint8_t>(code[e]).load(std::memory_order_relaxed); }
  void set(Index e, std::uint8_t c) { std::atomic_ref<std::uint8_t>(code[e]).store(c, std::memory_order_relaxed); }
  // After a swap near e: stale, unless its quad is unchanged and its last answer was a rejection by a
  // rule of the quad alone (the evaluation it saves would answer the same).
  void touch(Index e, bool quad_changed) {
    if (quad_changed || !keeps_while_quad_stands(get(e))) set(e, kStale);
  }
  // Whether a visit of e at this temperature can do anything: its evaluation is stale, or it is an
  // allowed swap with a chance of being accepted. Rejections and ties wait until a swap touches them.
  bool live(Index e, double temperature) {
    const std::uint8_t c = get(e);
    return c == kStale || (c == kAllowed && delta[e] < kHopeless * temperature);
  }
  // Caches a fresh evaluation; returns its code.
  std::uint8_t store(Index e, const SwapEval& ev, double floor) {
    const std::uint8_t c = !ev.allowed()       ? static_cast<std::uint8_t>(kRejected + static_cast<int>(ev.rejection))
                           : is_tie(ev, floor) ? std::uint8_t{kTie}
                                               : std::uint8_t{kAllowed};
    set(e, c);
    delta[e] = ev.delta;
    return c;
  }
};

// A sweep's visits are random within a block, so each one would wait on memory for the edge, then its
// triangles, then the triangle across. The visit 16 ahead asks for the edge's own rows, 8 ahead for its
// first triangle's rows, 4 ahead for the second's, 2 ahead for what lies around the quad, each read of the
// stage before by then in cache.
// Cache hits that a visit settles from its code alone are not followed.
bool will_evaluate(EvalCache& cache, Index e) {
  const std::uint8_t c = cache.get(e);
  return c == kStale || c == kAllowed;
}

void prefetch_edge(const OptMesh& m, const EvalCache& cache, Index e) {
  __builtin_prefetch(&m.edge_half[e]);
  __builtin_prefetch(&m.locked[e]);
  __builtin_prefetch(&cache.code[e]);
  __builtin_prefetch(&cache.delta[e]);
}

void prefetch_quad(const OptMesh& m, EvalCache& cache, Index e) {
  if (!will_evaluate(cache, e)) return;
  const Index t = m.edge_half[e] / 3;
  __builtin_prefetch(&m.tin->triangles[t]);
  __builtin_prefetch(&m.tin->neighbours[t]);
  __builtin_prefetch(&m.normals[t]);
  __builtin_prefetch(&m.edge_of[3 * t]);
}

void prefetch_far_side(const OptMesh& m, EvalCache& cache, Index e) {
  if (!will_evaluate(cache, e)) return;
  const Index h = m.edge_half[e], t = h / 3, n = m.tin->neighbours[t][h % 3];
  const Triangle& a = m.tin->triangles[t];
  __builtin_prefetch(&m.tin->triangles[n]);
  __builtin_prefetch(&m.tin->neighbours[n]);
  __builtin_prefetch(&m.normals[n]);
  __builtin_prefetch(&m.edge_of[3 * n]);
  for (Index v : a) __builtin_prefetch(&m.tin->vertices[v]);
}

void prefetch_around(const OptMesh& m, EvalCache& cache, Index e) {
  if (!will_evaluate(cache, e)) return;
  const Index h = m.edge_half[e], t = h / 3, n = m.tin->neighbours[t][h % 3];
  const double* energy = m.edge_energy.empty() ? nullptr : m.edge_energy.data();  // none for curvature
  for (Index x : {t, n})
    for (Index k = 0; k < 3; ++k) {
      if (const Index y = m.tin->neighbours[x][k]; y != kNone) __builtin_prefetch(&m.normals[y]);
      if (const Index id = m.edge_of[3 * x + k]; id != kNone && energy) __builtin_prefetch(energy + id);
      __builtin_prefetch(&m.valence[m.tin->triangles[x][k]]);
    }
  for (Index v : m.tin->triangles[n]) __builtin_prefetch(&m.tin->vertices[v]);
}

// Metropolis (eq. 5): an uphill change of x = delta / T is accepted with probability exp(-x), i.e. when
// u < exp(-x). From x = 0.5 up, exp(-x) < 1 / (1 + x + x^2/2) by at least 1.4 %, far beyond rounding, so
// most refusals are decided by that bound without calling exp, and every answer is the plain test's.
bool accepts_uphill(double u, double x) {
  if (x >= 0.5 && u * (1 + x * (1 + x / 2)) >= 1) return false;
  return u < std::exp(-x);
}

template <class T>
void shuffle(T* a, std::size_t n, Rng& rng) {
  for (std::size_t i = n; i > 1; --i) std::swap(a[i - 1], a[rng.below(static_cast<std::uint32_t>(i))]);
}

// What one region did in one temperature level.
struct RegionLevel {
  SwapCounters counters;
  double delta = 0;  // energy change
  bool quiet = false;  // some sweep made no swap
};

// The sweeps of one level over one region's edges: all of them, or with `owner` set, those whose
// edge_region is `region` (one byte read where owned_by() would read the edge's triangle and both ends'
// owners; a scan instead of a list of ids, 12 bytes a point less). Then only swaps whose four corners are
// owned by `region` are made: the region reads and writes nothing another region touches.
//
// A sweep visits the live edges (EvalCache::live) that it found at its start, in blocks of nearby ids
// (the TIN is in Hilbert order, see reorder.h) in random block order, shuffled within each block. After
// each block it visits the edges that the block's swaps woke, until none is left, each at most once per
// sweep: a swap that makes the next one possible (a crease zipping up) is followed within the sweep.
// The work thus follows the swaps: a settled area costs a scan of one byte per edge and sweep.
RegionLevel sweep_region(OptMesh& m, const std::uint8_t* owner, const std::uint8_t* edge_region,
                         std::uint8_t region, double temperature, int sweeps, std::uint8_t first_stamp, double floor,
                         Rng rng, EvalCache& cache, std::vector<double>* trace) {
  constexpr std::size_t kBlock = 2048;
  RegionLevel out;
  out.counters.trace = trace;
  std::vector<std::uint32_t> blocks;
  std::vector<Index> live, woken, batch;
  // Room for every edge at once, so the list never doubles: pages it does not fill are never touched
  // (apps/main.cpp maps large arrays on their own), where doubling touched up to twice what it holds.
  live.reserve(m.edges());
  std::size_t swaps = 0;
  std::uint8_t now = 0;
  auto wake = [&](Index a, bool quad_changed) {
    cache.touch(a, quad_changed);
    if (cache.get(a) != kStale || cache.stamp[a] == now || (owner && edge_region[a] != region)) return;
    cache.stamp[a] = now;
    woken.push_back(a);
  };
  // One evaluation buffer for the whole sweep: evaluate_swap writes every field it later reads, and a
  // fresh 200-byte SwapEval per visit was zero-filled each time (4 % of the search in perf).
  SwapEval ev;
  auto visit = [&](Index e) {
    ++out.counters.attempts;
    bool fresh = false;
    std::uint8_t code = cache.get(e);
    if (code == kStale) {
      evaluate_swap(m, e, ev);
      fresh = true;
      code = cache.store(e, ev, floor);
      if (code >= kRejected) ++out.counters.rejected[code - kRejected];
    }
    if (code != kAllowed) return;
    const double d = cache.delta[e];
    if (d > 0 && (d >= kHopeless * temperature || !accepts_uphill(rng.uniform(), d / temperature))) return;
    if (!fresh) evaluate_swap(m, e, ev);  // a cache hit has only the delta; apply needs the rest
    if (owner && (owner[ev.quad.r] != region || owner[ev.quad.s] != region)) return;  // on the border
    apply_swap(m, e, ev);
    out.delta += ev.delta;
    if (out.counters.trace) out.counters.trace->push_back(ev.delta);
    ++swaps;
    for_each_affected_edge(m, ev.quad.t, ev.quad.n, wake);
  };
  auto visit_all = [&](const Index* list, std::size_t n) {
    for (std::size_t i = 0; i < n; ++i) {
      if (i + 16 < n) prefetch_edge(m, cache, list[i + 16]);
      if (i + 8 < n) prefetch_quad(m, cache, list[i + 8]);
      if (i + 4 < n) prefetch_far_side(m, cache, list[i + 4]);
      if (i + 2 < n) prefetch_around(m, cache, list[i + 2]);
      visit(list[i]);
    }
  };
  for (int k = 0; k < sweeps && !out.quiet; ++k) {
    now = static_cast<std::uint8_t>(first_stamp + k);
    live.clear();
    for (Index e = 0; e < static_cast<Index>(m.edges()); ++e)
      if ((!owner || edge_region[e] == region) && cache.live(e, temperature)) {
        cache.stamp[e] = now;
        live.push_back(e);
      }
    swaps = 0;
    blocks.resize((live.size() + kBlock - 1) / kBlock);
    std::iota(blocks.begin(), blocks.end(), std::uint32_t{0});
    shuffle(blocks.data(), blocks.size(), rng);
    for (std::uint32_t b : blocks) {
      const std::size_t lo = b * kBlock, n = std::min(kBlock, live.size() - lo);
      shuffle(live.data() + lo, n, rng);
      visit_all(live.data() + lo, n);
      while (!woken.empty()) {
        batch.swap(woken);
        woken.clear();
        shuffle(batch.data(), batch.size(), rng);
        visit_all(batch.data(), batch.size());
      }
    }
    out.counters.swaps += swaps;
    out.quiet = swaps == 0;
  }
  return out;
}

}  // namespace

double initial_temperature(const OptMesh& m, const OptimizeOptions& o, const ChainStart& start, double floor) {
  // Every edge evaluated once (30 M at 10 M points): a large TIN's two halves of the edges on two threads,
  // each writing its uphill changes from the start of its own part of one buffer; the second part then
  // moves down behind the first, so the list is the one-thread list, in the same order.
  const std::size_t ne = m.edges();
  const bool split = o.threads >= 2 && worth_two_threads(ne);
  std::unique_ptr<double[]> buffer(new double[std::max<std::size_t>(ne, 1)]);  // pages it never fills stay untouched
  double lowest[2] = {0, 0};
  std::size_t found[2] = {0, 0};
  in_halves(split, [&](int k) {
    const HalfRange r = half_of(ne, k, split);
    SwapEval ev;
    for (std::size_t e = r.begin; e < r.end; ++e) {
      evaluate_swap(m, static_cast<Index>(e), ev);
      if (!ev.allowed() || is_tie(ev, floor)) continue;
      lowest[k] = std::min(lowest[k], ev.delta);
      if (ev.delta > 0 && o.schedule == Schedule::Adaptive) buffer[r.begin + found[k]++] = ev.delta;
    }
  });
  if (const std::size_t second = half_of(ne, 1, true).begin; split && found[0] < second)
    std::copy_n(buffer.get() + second, found[1], buffer.get() + found[0]);  // downwards: overlap is fine
  double* const uphill = buffer.get();
  std::size_t n = found[0] + found[1];
  const double most_negative = std::min(lowest[0], lowest[1]);
  const double factor = start.t0_factor;
  // Paper: nothing lowers F, nothing to do. Adaptive: uphill moves can still lead out of a local minimum.
  if (o.schedule == Schedule::Paper || n == 0) return -factor * most_negative;
  // Adaptive: with factor 1 a typical (median) uphill swap is accepted with probability 1/4 at first;
  // a median does not grow with the number of edges as the paper's minimum does. A hot start takes the
  // median of the uphill swaps that matter: on piecewise-planar ground most are the rounding noise of
  // nearly coplanar normals (1e-5 against real changes of 0.1-10), whose median starts nearly frozen.
  if (start.hot) {
    double mean = 0;
    for (std::size_t k = 0; k < n; ++k) mean += uphill[k] / static_cast<double>(n);
    n = static_cast<std::size_t>(std::remove_if(uphill, uphill + n, [&](double d) { return d < kNoiseUphill * mean; }) - uphill);
  }
  std::nth_element(uphill, uphill + n / 2, uphill + n);
  return factor * uphill[n / 2] / (2 * std::log(2.0));
}

namespace {

// The regions one temperature level sweeps: the whole TIN, or (large TINs, two threads) two halves whose
// border moves by the golden ratio of the triangle count every level, so no edge stays on it for long.
// The result depends on the number of regions, not on timing.
class Regions {
 public:
  Regions(const OptMesh& m, const OptimizeOptions& o, const SwapCounters& counters)
      : two_(o.threads >= 2 && m.edges() >= kParallelEdges && !counters.trace) {}
  int count() const { return two_ ? 2 : 1; }
  bool two() const { return two_; }

  // Moves the border for `level` (two regions only).
  void place(const OptMesh& m, int level) {
    if (!two_) return;
    const double nt = static_cast<double>(m.tin->triangles.size());
    split_in_two(m, static_cast<std::size_t>(std::fmod(level * 0.6180339887498949, 1.0) * nt), split_);
  }
  const std::uint8_t* owner() const { return two_ ? split_.owner.data() : nullptr; }
  const std::uint8_t* edge_region() const { return two_ ? split_.edge_region.data() : nullptr; }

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
  // Both regions stamp a sweep with the same value; stamps start afresh before they would repeat.
  if (cache.next_stamp + sweeps > 255) {
    std::fill(cache.stamp.begin(), cache.stamp.end(), std::uint8_t{0});
    cache.next_stamp = 1;
  }
  const auto first_stamp = static_cast<std::uint8_t>(cache.next_stamp);
  cache.next_stamp += sweeps;
  in_halves(regions.two(), [&](int r) {
    const Rng rng(o.seed ^ (0x9e3779b97f4a7c15ull * static_cast<std::uint64_t>(2 * level + r + 1)));
    parts[r] = sweep_region(m, regions.owner(), regions.edge_region(), static_cast<std::uint8_t>(r), temperature, sweeps,
                            first_stamp, floor, rng, cache, regions.two() ? nullptr : trace);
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

AnnealResult anneal(OptMesh& m, const OptimizeOptions& o, const ChainStart& start, double floor,
                    SwapCounters& counters,
                    std::vector<LevelLog>& log, const LevelFn& on_level) {
  AnnealResult result;
  result.t0 = initial_temperature(m, o, start, floor);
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
