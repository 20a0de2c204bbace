#include "optimize/optimize.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>

#include "optimize/anneal.h"
#include "optimize/pilot.h"
#include "core/error.h"
#include "core/fork_join.h"
#include "optimize/regions.h"
#include "core/reorder.h"
#include "core/rng.h"
#include "core/spill.h"

namespace tinopt {

namespace {

// Random allowed swaps regardless of energy: how tests corrupt a mesh before recovering it.
void randomize(OptMesh& m, std::size_t swaps, std::uint64_t seed, SwapCounters& counters) {
  if (m.edges() == 0) return;
  Rng rng(seed);
  // Bounded: a mesh where nearly nothing may be swapped must not spin forever.
  for (std::size_t tries = 0; counters.swaps < swaps && tries < 100 * swaps + 1000; ++tries) {
    const Index e = static_cast<Index>(rng.below(static_cast<std::uint32_t>(m.edges())));
    const SwapEval ev = evaluate_swap(m, e);
    counters.count(ev);
    if (!ev.allowed()) continue;
    apply_swap(m, e, ev);
    ++counters.swaps;
  }
}

// Marks the interior edges joining the given vertex pairs (original numbering) as never swapped.
void lock_edges(OptMesh& m, const std::vector<Index>& old_of_new, const std::vector<std::array<Index, 2>>& pairs) {
  if (pairs.empty()) return;
  std::vector<Index> new_of_old(old_of_new.size());
  for (std::size_t i = 0; i < old_of_new.size(); ++i) new_of_old[old_of_new[i]] = static_cast<Index>(i);
  std::vector<std::uint64_t> wanted;
  for (const auto& [a, b] : pairs) {
    if (a < 0 || b < 0 || static_cast<std::size_t>(std::max(a, b)) >= new_of_old.size())
      throw Error("locked edge (" + std::to_string(a) + ", " + std::to_string(b) + ") names a missing vertex");
    wanted.push_back(undirected_edge_key(new_of_old[a], new_of_old[b]));
  }
  std::sort(wanted.begin(), wanted.end());
  for (Index e = 0; e < static_cast<Index>(m.edges()); ++e) {
    const Quad q = quad_of(m, e);
    m.locked[e] = std::binary_search(wanted.begin(), wanted.end(), undirected_edge_key(q.p, q.q));
  }
}

}  // namespace

ChainStart chain_start(const OptimizeOptions& o, int chain, int chains, bool pilot_hot) {
  if (o.t0_factor > 0) return {o.t0_factor, false};
  if (o.schedule == Schedule::Paper) return {2.0, false};
  if (chains > 1 ? chain % 2 == 0 : pilot_hot)
    return {o.hot_factor > 0 ? o.hot_factor : chains > 1 ? kHotStart : kPilotHotStart, true};
  return {kColdStart, false};
}
double effective_t0_factor(const OptimizeOptions& o) { return chain_start(o, 0, 1).t0_factor; }
int effective_sweeps_per_level(const OptimizeOptions& o) {
  return o.sweeps_per_level > 0 ? o.sweeps_per_level : o.schedule == Schedule::Paper ? 5 : 2;
}
int effective_chains(const OptimizeOptions& o, std::size_t triangles) {
  if (o.chains > 0) return o.chains;
  // About four 100 k-triangle runs of work at most: cheap insurance against an unlucky local minimum.
  return static_cast<int>(std::clamp<std::size_t>(400'000 / std::max<std::size_t>(triangles, 1), 1, 4));
}

namespace {

// What one annealing chain did.
struct ChainResult {
  SwapCounters counters;
  std::vector<LevelLog> log;
  AnnealResult anneal;
  double energy = 0;
};

// Anneals and then settles (greedy) one chain; chain 0 uses the seed itself, so one chain is the plain run.
ChainResult run_chain(OptMesh& m, const OptimizeOptions& o, int k, int chains, bool pilot_hot, double floor,
                      const LevelFn& on_level) {
  OptimizeOptions ok = o;
  if (k > 0) {
    // Not seed + k: then chain k of seed s would be chain k - 1 of seed s + 1, and near seeds would share chains.
    std::uint64_t x = o.seed ^ (0xd1b54a32d192ed03ull * static_cast<std::uint64_t>(k));
    ok.seed = Rng::splitmix64(x);
  }
  ChainResult c;
  c.anneal = anneal(m, ok, chain_start(o, k, chains, pilot_hot), floor, c.counters, c.log, on_level);
  greedy(m, floor, c.counters, o.threads);  // settle into the local minimum the cooling left us near
  c.energy = cached_energy(m);
  return c;
}

// Runs the chains (two at a time on two threads when each is small enough to run on one) and leaves the
// one with the lowest F (the first of equals) in `m` and its TIN. The automatic chains of a small TIN also
// compete with greedy descent from the input, which is kept only when its F is lower still (a town of
// roofs: every chain cuts a crease somewhere, best-first none). Returns the index of the best chain.
int anneal_chains(OptMesh& m, const OptimizeOptions& o, int chains, double floor, OptimizeReport& rep,
                  SwapCounters& counters, const LevelFn& on_level) {
  const bool with_greedy = chains > 1 && o.chains == 0 && automatic_start(o);
  // Chain 0 works in place; the others, and greedy last, on copies made before it starts.
  std::vector<Tin> tins(static_cast<std::size_t>(chains - 1 + (with_greedy ? 1 : 0)), *m.tin);
  std::vector<OptMesh> meshes(tins.size(), m);
  for (std::size_t k = 0; k < tins.size(); ++k) meshes[k].tin = &tins[k];
  auto mesh = [&](int k) -> OptMesh& { return k == 0 ? m : meshes[k - 1]; };
  std::vector<ChainResult> runs(static_cast<std::size_t>(chains));
  const bool parallel = o.threads >= 2 && chains > 1 && m.edges() < kParallelEdges;
  // In parallel, this thread runs the even chains and the other the odd ones; only chain 0 reports levels.
  in_halves(parallel, [&](int first) {
    for (int k = first; k < chains; k += parallel ? 2 : 1)
      runs[k] = run_chain(mesh(k), o, k, chains, rep.pilot.start == PilotStart::Hot, floor, k == 0 ? on_level : LevelFn{});
  });
  int best = 0;
  for (int k = 0; k < chains; ++k) {
    counters.add(runs[k].counters);
    rep.chain_energy.push_back(runs[k].energy);
    if (runs[k].energy < runs[best].energy) best = k;
  }
  if (with_greedy) {
    greedy(meshes.back(), floor, counters, o.threads);
    rep.greedy_candidate = true;
    rep.greedy_energy = cached_energy(meshes.back());
    rep.greedy_kept = rep.greedy_energy < runs[best].energy;
  }
  if (best > 0 || rep.greedy_kept) {
    const std::size_t copy = rep.greedy_kept ? meshes.size() - 1 : static_cast<std::size_t>(best - 1);
    Tin* tin = m.tin;
    tin->triangles = std::move(tins[copy].triangles);
    tin->neighbours = std::move(tins[copy].neighbours);
    m = std::move(meshes[copy]);
    m.tin = tin;
  }
  if (rep.greedy_kept) return best;  // no annealing levels to report
  const ChainResult& b = runs[best];
  rep.levels = b.anneal.levels;
  rep.regions = b.anneal.regions;
  rep.max_levels_hit = b.anneal.max_levels_hit;
  rep.t0 = b.anneal.t0;
  rep.log = b.log;
  return best;
}

// The optimised functional, taken from the table when it is one of its four columns.
double functional(const EnergyTable& e, const Tin& tin, const EnergyParams& p) {
  if (p.kind == EnergyKind::Cosine) return e.Fc;
  if (p.kind == EnergyKind::Angle) return e.Fa;
  return total_energy(tin, p);
}

void check_options(const OptimizeOptions& o) {
  if (!(o.energy.gamma >= 1.0) || !std::isfinite(o.energy.gamma))
    throw Error("gamma must be at least 1, got " + std::to_string(o.energy.gamma));
  if (!(o.rules.max_dihedral > 0) || o.rules.max_dihedral > std::numbers::pi)
    throw Error("the dihedral ceiling must lie in (0, 180] degrees");
  if (!(o.rules.min_thickness >= 0 && o.rules.min_thickness < 0.5))
    throw Error("min-thickness must lie in [0, 0.5), got " + std::to_string(o.rules.min_thickness));
  if (!(o.cooling > 0 && o.cooling < 1)) throw Error("cooling must lie strictly between 0 and 1");
  if (o.t0_factor < 0 || !std::isfinite(o.t0_factor)) throw Error("t0-factor must be positive");
  if (o.sweeps_per_level < 0 || o.sweeps_per_level > 200) throw Error("sweeps-per-level must lie in [1, 200]");
  if (o.max_levels < 1) throw Error("max-levels must be at least 1");
  if (o.threads < 1) throw Error("threads must be at least 1");
  if (o.chains < 0) throw Error("chains must be at least 1 (0: automatic)");
}

}  // namespace

OptimizeReport optimize(Tin& tin, const OptimizeOptions& o, const LevelFn& on_level) {
  check_options(o);
  const auto t0 = std::chrono::steady_clock::now();
  OptimizeReport rep;
  rep.faces = tin.triangles.size();
  rep.strategy = to_string(o.strategy);
  rep.energy = to_string(o.energy.kind);
  rep.schedule = o.strategy == Strategy::Anneal ? to_string(o.schedule) : "";
  rep.gamma = o.energy.gamma;
  rep.max_dihedral_deg = o.rules.max_dihedral * 180 / std::numbers::pi;
  rep.min_thickness = o.rules.min_thickness;
  rep.seed = o.seed;
  if (o.strategy == Strategy::None) {
    rep.before = energy_table(tin, o.energy.gamma);
    rep.energy_before = functional(rep.before, tin, o.energy);
    rep.energy_after = rep.energy_before;
    rep.after = rep.before;
    rep.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return rep;
  }
  // F after must never exceed F before: the way back, in the caller's numbering, parked on disk (12 bytes a
  // triangle that the optimiser's arrays can use).
  static const std::vector<Triangle> nothing;  // both branches lvalues: no copy of the triangles on the way
  Parked<Triangle> input(o.strategy == Strategy::Anneal ? tin.triangles : nothing);
  const bool curvature = o.energy.kind == EnergyKind::Curvature;  // not a column of the table: caller's order
  if (curvature) rep.energy_before = total_energy(tin, o.energy);
  // Work in Hilbert order (cache-friendly sweeps); the caller gets its vertex order back at the end.
  Reordering order = reorder_for_locality(tin);
  // Table 1, before and after, in Hilbert order too, where its reads are in sequence. With the caller's
  // numbering and exact sums it has the bits energy_table gives the caller's TIN (check_result in tests).
  rep.before = energy_table(tin, o.energy.gamma, &order.old_vertex);
  if (!curvature) rep.energy_before = functional(rep.before, tin, o.energy);
  if (wants_pilot(o, tin.triangles.size())) rep.pilot = run_pilot(tin, order.old_vertex, o);
  OptMesh m = make_opt_mesh(tin, o.energy, o.rules);
  lock_edges(m, order.old_vertex, o.locked_edges);
  // The way back to the caller's order waits on disk during the search too (12 bytes a point).
  Parked<Index> old_vertex(order.old_vertex), old_triangle(order.old_triangle);
  order = {};
  const double floor = tie_floor(m);
  SwapCounters counters;
  const auto t1 = std::chrono::steady_clock::now();
  switch (o.strategy) {
    case Strategy::None:  // handled above
      break;
    case Strategy::Greedy:
      greedy(m, floor, counters, o.threads);
      break;
    case Strategy::Randomize:
      randomize(m, o.random_swaps, o.seed, counters);
      break;
    case Strategy::Anneal:
      if (rep.pilot.start == PilotStart::Greedy) {  // the pilot found annealing no better than greedy
        greedy(m, floor, counters, o.threads);
        break;
      }
      rep.chains = effective_chains(o, tin.triangles.size());
      rep.chain = anneal_chains(m, o, rep.chains, floor, rep, counters, on_level);
      if (rep.greedy_kept) break;
      rep.t0_factor = chain_start(o, rep.chain, rep.chains, rep.pilot.start == PilotStart::Hot).t0_factor;
      rep.sweeps_per_level = effective_sweeps_per_level(o);
      rep.cooling = o.cooling;
      break;
  }
  const auto t2 = std::chrono::steady_clock::now();
  m = OptMesh{};  // its arrays go before the energy table and restore_order below make theirs
  order = {old_vertex.take(), old_triangle.take()};
  rep.after = energy_table(tin, o.energy.gamma, &order.old_vertex);
  restore_order(tin, order);
  rep.energy_after = functional(rep.after, tin, o.energy);  // the TIN is back in the caller's order
  // Both tables add the terms a fresh energy_table of the caller's TIN would, exactly, so an unchanged TIN
  // gives the same bits; a changed one whose F ended above the input's, by rounding or by the annealing
  // itself, is given back as it was.
  if (o.strategy == Strategy::Anneal && rep.energy_after > rep.energy_before) {
    tin.triangles = input.take();
    build_neighbours(tin);
    rep.restored_input = true;
    rep.after = rep.before;
    rep.energy_after = rep.energy_before;
  }
  rep.attempts = counters.attempts;
  rep.swaps = counters.swaps;
  rep.rejected = counters.rejected;
  const auto t3 = std::chrono::steady_clock::now();
  rep.seconds = std::chrono::duration<double>(t3 - t0).count();
  rep.seconds_setup = std::chrono::duration<double>(t1 - t0).count();
  rep.seconds_search = std::chrono::duration<double>(t2 - t1).count();
  rep.seconds_finish = std::chrono::duration<double>(t3 - t2).count();
  return rep;
}

}  // namespace tinopt
