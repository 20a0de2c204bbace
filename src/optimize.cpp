#include "optimize.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>

#include "anneal.h"
#include "error.h"
#include "reorder.h"
#include "rng.h"

namespace tinopt {

const char* to_string(Strategy s) {
  switch (s) {
    case Strategy::Anneal: return "anneal";
    case Strategy::Greedy: return "greedy";
    case Strategy::None: return "none";
    case Strategy::Randomize: return "randomize";
  }
  return "?";
}

const char* to_string(Schedule s) { return s == Schedule::Paper ? "paper" : "adaptive"; }

const char* to_string(EnergyKind k) {
  switch (k) {
    case EnergyKind::Cosine: return "c";
    case EnergyKind::Angle: return "alpha";
    case EnergyKind::Curvature: return "curvature";
  }
  return "?";
}

const char* to_string(Rejection r) {
  switch (r) {
    case Rejection::None: return "none";
    case Rejection::Locked: return "locked";
    case Rejection::Valence: return "valence";
    case Rejection::Upward: return "upward";
    case Rejection::ExistingEdge: return "existing_edge";
    case Rejection::Degenerate: return "degenerate";
    case Rejection::Dihedral: return "dihedral";
  }
  return "?";
}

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
  auto key = [](Index a, Index b) {
    return (static_cast<std::uint64_t>(std::min(a, b)) << 32) | static_cast<std::uint32_t>(std::max(a, b));
  };
  std::vector<std::uint64_t> wanted;
  for (const auto& [a, b] : pairs) {
    if (a < 0 || b < 0 || static_cast<std::size_t>(std::max(a, b)) >= new_of_old.size())
      throw Error("locked edge (" + std::to_string(a) + ", " + std::to_string(b) + ") names a missing vertex");
    wanted.push_back(key(new_of_old[a], new_of_old[b]));
  }
  std::sort(wanted.begin(), wanted.end());
  for (Index e = 0; e < static_cast<Index>(m.edges()); ++e) {
    const Quad q = quad_of(m, e);
    m.locked[e] = std::binary_search(wanted.begin(), wanted.end(), key(q.p, q.q));
  }
}

}  // namespace

double effective_t0_factor(const OptimizeOptions& o) {
  return o.t0_factor > 0 ? o.t0_factor : o.schedule == Schedule::Paper ? 2.0 : 1.0;
}
int effective_sweeps_per_level(const OptimizeOptions& o) {
  return o.sweeps_per_level > 0 ? o.sweeps_per_level : o.schedule == Schedule::Paper ? 5 : 2;
}

namespace {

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
  if (!(o.cooling > 0 && o.cooling < 1)) throw Error("cooling must lie strictly between 0 and 1");
  if (o.t0_factor < 0 || !std::isfinite(o.t0_factor)) throw Error("t0-factor must be positive");
  if (o.sweeps_per_level < 0) throw Error("sweeps-per-level must be at least 1");
  if (o.max_levels < 1) throw Error("max-levels must be at least 1");
  if (o.threads < 1) throw Error("threads must be at least 1");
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
  rep.seed = o.seed;
  rep.before = energy_table(tin, o.energy.gamma);

  rep.energy_before = functional(rep.before, tin, o.energy);
  if (o.strategy == Strategy::None) {
    rep.energy_after = rep.energy_before;
    rep.after = rep.before;
    rep.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return rep;
  }
  // F after must never exceed F before: the way back, in the caller's numbering (12 bytes a triangle).
  const std::vector<Triangle> input = o.strategy == Strategy::Anneal ? tin.triangles : std::vector<Triangle>{};
  // Work in Hilbert order (cache-friendly sweeps); the caller gets its vertex order back at the end.
  const Reordering order = reorder_for_locality(tin);
  OptMesh m = make_opt_mesh(tin, o.energy, o.rules);
  lock_edges(m, order.old_vertex, o.locked_edges);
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
    case Strategy::Anneal: {
      const AnnealResult a = anneal(m, o, floor, counters, rep.log, on_level);
      rep.levels = a.levels;
      rep.regions = a.regions;
      rep.max_levels_hit = a.max_levels_hit;
      rep.t0 = a.t0;
      rep.t0_factor = effective_t0_factor(o);
      rep.sweeps_per_level = effective_sweeps_per_level(o);
      rep.cooling = o.cooling;
      greedy(m, floor, counters, o.threads);  // settle into the local minimum the cooling left us near
      break;
    }
  }
  const auto t2 = std::chrono::steady_clock::now();
  restore_order(tin, order);
  rep.after = energy_table(tin, o.energy.gamma);
  rep.energy_after = functional(rep.after, tin, o.energy);
  // Compared in the caller's numbering and order (an unchanged TIN gives the same bits); a changed one
  // whose F ended above the input's, by rounding or by the annealing itself, is given back as it was.
  if (o.strategy == Strategy::Anneal && rep.energy_after > rep.energy_before) {
    tin.triangles = input;
    build_neighbours(tin);
    rep.restored_best = true;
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
