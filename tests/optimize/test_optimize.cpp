#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <iomanip>
#include <numbers>
#include <numeric>

#include "core/error.h"
#include "core/fork_join.h"
#include "mesh_fixtures.h"
#include "optimize/anneal.h"
#include "optimize/optimize.h"
#include "core/predicates.h"
#include "core/reorder.h"
#include "optimize/regions.h"
#include "core/validate.h"

namespace tinopt {
namespace {

using std::numbers::pi;

std::string first_problem(const Validation& v) { return v.problems.empty() ? "" : v.problems.front(); }

bool same_vertices(const Tin& a, const Tin& b) {
  return a.vertices.size() == b.vertices.size() &&
         std::memcmp(a.vertices.data(), b.vertices.data(), a.vertices.size() * sizeof(Vec3)) == 0;
}

bool same_connectivity(const Tin& a, const Tin& b) {
  return a.triangles == b.triangles && a.neighbours == b.neighbours;
}

// The triangles as a sorted list, each rotated to lead with its smallest corner (orientation kept).
std::vector<Triangle> triangle_set(const Tin& tin) {
  std::vector<Triangle> out;
  for (Triangle t : tin.triangles) {
    while (t[0] > t[1] || t[0] > t[2]) t = {t[1], t[2], t[0]};
    out.push_back(t);
  }
  std::sort(out.begin(), out.end());
  return out;
}

// Same vertices and same triangles, whatever order the triangles are stored in.
bool same_mesh(const Tin& a, const Tin& b) { return same_vertices(a, b) && triangle_set(a) == triangle_set(b); }

// What every optimisation must guarantee, whatever the strategy: see optimize.h and section 3.3.
void check_result(const Tin& in, const Tin& out, const OptimizeOptions& o, const OptimizeReport& rep) {
  const Validation v = validate(out);
  EXPECT_TRUE(v.ok) << first_problem(v);
  EXPECT_TRUE(same_vertices(in, out));
  EXPECT_EQ(out.triangles.size(), in.triangles.size());
  EXPECT_EQ(test::boundary_edges(out), test::boundary_edges(in));
  std::size_t down = 0;
  for (const Triangle& t : out.triangles)
    if (orient2d(out.vertices[t[0]], out.vertices[t[1]], out.vertices[t[2]]) <= 0) ++down;
  EXPECT_EQ(down, 0u) << "triangles facing down";

  // Every edge the optimiser created obeys the dihedral ceiling (it is checked whenever a face changes).
  const std::set<test::EdgeKey> old_edges = test::all_edges(in);
  std::size_t created = 0, too_sharp = 0;
  double sharpest = 0;
  for (const auto& [key, s] : test::edge_sides(out)) {
    if (s.t1 == kNone || old_edges.count(key)) continue;
    ++created;
    const Vec3 n0 = test::ref_normal(out, s.t0), n1 = test::ref_normal(out, s.t1);
    if (test::is_zero_vec(n0) || test::is_zero_vec(n1)) continue;
    const double a = test::ref_angle(n0, n1);
    sharpest = std::max(sharpest, a);
    if (a > o.rules.max_dihedral + 1e-9) ++too_sharp;
  }
  EXPECT_EQ(too_sharp, 0u) << "sharpest new edge " << sharpest * 180 / pi << " degrees, tau "
                           << o.rules.max_dihedral * 180 / pi;
  EXPECT_LE(created, rep.swaps);  // a swap creates one edge

  EXPECT_EQ(rep.faces, in.triangles.size());
  EXPECT_EQ(rep.strategy, to_string(o.strategy));
  EXPECT_LE(rep.swaps, rep.attempts);
  EXPECT_LE(std::accumulate(rep.rejected.begin(), rep.rejected.end(), std::size_t{0}), rep.attempts);
  EXPECT_EQ(rep.energy_before, total_energy(in, o.energy));
  EXPECT_EQ(rep.energy_after, total_energy(out, o.energy));
  test::expect_same_table(rep.before, energy_table(in, o.energy.gamma));
  test::expect_same_table(rep.after, energy_table(out, o.energy.gamma));
  if (o.strategy != Strategy::Randomize) {
    EXPECT_LE(rep.energy_after, rep.energy_before) << std::setprecision(17) << rep.energy_after << " > "
                                                    << rep.energy_before;
  }
}

// Runs optimize() on a copy of `in`, checks the invariants and returns the result.
Tin run_checked(const Tin& in, const OptimizeOptions& o, OptimizeReport* report = nullptr) {
  Tin out = in;
  const OptimizeReport rep = optimize(out, o);
  check_result(in, out, o, rep);
  if (report) *report = rep;
  return out;
}

OptimizeOptions options(Strategy s, Schedule schedule = Schedule::Adaptive) {
  OptimizeOptions o;
  o.strategy = s;
  o.schedule = schedule;
  if (s == Strategy::Randomize) o.random_swaps = 500;
  return o;
}

TEST(OptimizeInvariants, HoldForEveryStrategyOnRandomTerrain) {
  const Tin tin = test::random_terrain(600, 61);
  struct Case {
    Strategy s;
    Schedule schedule;
  };
  for (const Case& c : {Case{Strategy::Greedy, Schedule::Adaptive}, Case{Strategy::Anneal, Schedule::Adaptive},
                        Case{Strategy::Anneal, Schedule::Paper}, Case{Strategy::Randomize, Schedule::Adaptive}})
    for (double tau_deg : {120.0, 60.0}) {
      SCOPED_TRACE(std::string(to_string(c.s)) + " " + to_string(c.schedule) + " tau " + std::to_string(tau_deg));
      OptimizeOptions o = options(c.s, c.schedule);
      o.rules.max_dihedral = tau_deg * pi / 180;
      OptimizeReport rep;
      const Tin out = run_checked(tin, o, &rep);
      EXPECT_GT(rep.swaps, 0u);
      if (c.s == Strategy::Randomize) {
        EXPECT_EQ(rep.swaps, 500u);
      } else {
        EXPECT_LT(rep.energy_after, rep.energy_before);
      }
    }
}

TEST(OptimizeInvariants, HoldForEveryEnergy) {
  const Tin tin = test::random_terrain(400, 62);
  const EnergyParams energies[] = {{EnergyKind::Cosine, 1.0}, {EnergyKind::Angle, 1.0},
                                   {EnergyKind::Angle, 2.5}, {EnergyKind::Curvature, 1.0}};
  for (const EnergyParams& ep : energies)
    for (Strategy s : {Strategy::Greedy, Strategy::Anneal}) {
      SCOPED_TRACE(std::string(to_string(ep.kind)) + " " + std::to_string(ep.gamma) + " " + to_string(s));
      OptimizeOptions o = options(s);
      o.energy = ep;
      run_checked(tin, o);
    }
}

TEST(OptimizeInvariants, HoldOnRoadTestdata) {
  const Tin tin = test::road_tin();
  ASSERT_GT(tin.triangles.size(), 9000u);
  OptimizeReport rep;
  for (Strategy s : {Strategy::Greedy, Strategy::Randomize}) {
    SCOPED_TRACE(to_string(s));
    run_checked(tin, options(s), &rep);
    EXPECT_GT(rep.swaps, 0u);
  }
  // Annealing the full road costs ~1 s in Release: cap the levels to keep the sanitizer build fast.
  OptimizeOptions o = options(Strategy::Anneal);
  o.max_levels = 8;
  run_checked(tin, o, &rep);
  EXPECT_LT(rep.energy_after, rep.energy_before);
  // The paper's T0 is far hotter than the adaptive one: stop after three levels, while still hot.
  o.schedule = Schedule::Paper;
  o.max_levels = 3;
  run_checked(tin, o, &rep);
  EXPECT_TRUE(rep.max_levels_hit);
  o.rules.max_dihedral = 60 * pi / 180;
  o.strategy = Strategy::Greedy;
  run_checked(tin, o);
}

// Greedy through the building blocks, recording every swap's delta.
struct GreedyRun {
  std::vector<double> trace;
  double f_before = 0, f_after = 0, floor = 0;
  SwapCounters counters;
};

GreedyRun run_greedy(OptMesh& m) {
  GreedyRun g;
  g.f_before = total_energy(*m.tin, m.energy);
  g.floor = tie_floor(m);
  g.counters.trace = &g.trace;
  greedy(m, g.floor, g.counters);
  g.f_after = total_energy(*m.tin, m.energy);
  return g;
}

void check_greedy(OptMesh& m, const GreedyRun& g) {
  ASSERT_FALSE(g.trace.empty());
  EXPECT_EQ(g.trace.size(), g.counters.swaps);
  std::size_t not_down = 0;
  for (double d : g.trace)
    if (!(d < 0)) ++not_down;
  EXPECT_EQ(not_down, 0u) << "greedy made swaps that do not lower F";
  const double sum = std::accumulate(g.trace.begin(), g.trace.end(), 0.0);
  EXPECT_NEAR(sum, g.f_after - g.f_before, 1e-9 * g.f_before);
  // A local minimum: no allowed swap left that lowers F by more than a tie.
  std::size_t improving = 0;
  for (Index e = 0; e < static_cast<Index>(m.edges()); ++e) {
    const SwapEval ev = evaluate_swap(m, e);
    if (ev.allowed() && ev.delta < 0 && !is_tie(ev, g.floor)) ++improving;
  }
  EXPECT_EQ(improving, 0u);
  EXPECT_LT(cache_discrepancy(m), 1e-9);
}

TEST(OptimizeGreedy, TraceIsDownhillAndEndsInALocalMinimum) {
  const EnergyParams energies[] = {{EnergyKind::Cosine, 1.0}, {EnergyKind::Cosine, 4.0}, {EnergyKind::Angle, 1.0},
                                   {EnergyKind::Angle, 2.5}, {EnergyKind::Curvature, 1.0}};
  for (const EnergyParams& ep : energies) {
    SCOPED_TRACE(std::string(to_string(ep.kind)) + " " + std::to_string(ep.gamma));
    Tin tin = test::random_terrain(800, 71);
    OptMesh m = make_opt_mesh(tin, ep, {});
    const GreedyRun g = run_greedy(m);
    check_greedy(m, g);
    EXPECT_TRUE(validate(tin).ok);
  }
}

// Large enough (over 100 k triangles) that split_in_two marks the halves on two threads.
TEST(Regions, HalvesOwnExactlyTheVerticesWhoseTrianglesAllLieInThem) {
  Tin tin = test::random_terrain(60000, 76);
  reorder_for_locality(tin);  // as the optimiser does: each half is then one compact area
  const OptMesh m = make_opt_mesh(tin, {}, {});
  const std::size_t nt = tin.triangles.size(), nv = tin.vertices.size();
  ASSERT_GE(nt, 100'000u);
  Split split;
  for (std::size_t offset : {std::size_t{0}, nt / 3, nt - 1}) {
    split_in_two(m, offset, split);
    // The definition, one triangle at a time: bit 1 for a triangle of half 0, bit 2 for half 1.
    std::vector<int> halves(nv, 0);
    for (std::size_t t = 0; t < nt; ++t)
      for (Index v : tin.triangles[t]) halves[v] |= (t + nt - offset) % nt < nt / 2 ? 1 : 2;
    std::size_t border = 0, differ = 0;
    for (std::size_t v = 0; v < nv; ++v) {
      const int want = halves[v] == 1 ? 0 : halves[v] == 2 ? 1 : kBorder;
      differ += split.owner[v] != want;
      border += want == kBorder;
    }
    EXPECT_EQ(differ, 0u) << "offset " << offset;
    EXPECT_GT(border, 0u);
    std::size_t wrong_edges = 0, in_halves = 0;
    for (Index e = 0; e < static_cast<Index>(m.edges()); ++e) {
      const Quad q = quad_of(m, e);
      const int want = split.owner[q.p] == split.owner[q.q] && split.owner[q.p] != kBorder ? split.owner[q.p] : kBorder;
      wrong_edges += split.edge_region[e] != want;
      in_halves += want != kBorder;
    }
    EXPECT_EQ(wrong_edges, 0u) << "offset " << offset;
    EXPECT_GT(in_halves, m.edges() * 9 / 10);
  }
}

TEST(Regions, TilesOwnExactlyTheVerticesWhoseTrianglesAllLieInThem) {
  Tin tin = test::random_terrain(3000, 75);
  const OptMesh m = make_opt_mesh(tin, {}, {});
  const std::size_t nt = tin.triangles.size();
  // Every third edge: what a later pass lists is its tile's share of a given list.
  std::vector<Index> among;
  for (Index e = 0; e < static_cast<Index>(m.edges()); e += 3) among.push_back(e);
  for (const std::size_t offset : {std::size_t{0}, nt / 3, nt + 5})
    for (const bool some : {false, true}) {
      SCOPED_TRACE("offset " + std::to_string(offset) + (some ? ", among every third edge" : ""));
      Tiles tiles;
      split_in_tiles(m, 7, offset, tiles, some ? &among : nullptr);
      ASSERT_EQ(tiles.edges.size(), 7u);
      // The tile of triangle t is its place from `offset` on, round the end, times 7 / nt; a vertex's
      // owner must be the tile all its triangles share.
      std::vector<std::set<std::size_t>> tiles_of(tin.vertices.size());
      for (std::size_t t = 0; t < nt; ++t)
        for (Index v : tin.triangles[t]) tiles_of[v].insert((t + nt - offset % nt) % nt * 7 / nt);
      std::size_t border = 0;
      for (std::size_t v = 0; v < tin.vertices.size(); ++v) {
        if (tiles_of[v].size() == 1) {
          EXPECT_EQ(tiles.owner[v], *tiles_of[v].begin());
        } else {
          EXPECT_EQ(tiles.owner[v], kTileBorder);
          ++border;
        }
      }
      EXPECT_GT(border, 0u);
      std::size_t listed = 0;
      for (std::size_t k = 0; k < 7; ++k) {
        EXPECT_TRUE(std::is_sorted(tiles.edges[k].begin(), tiles.edges[k].end()));
        for (Index e : tiles.edges[k]) {
          const Quad q = quad_of(m, e);
          EXPECT_EQ(tiles.owner[q.p], k);
          EXPECT_EQ(tiles.owner[q.q], k);
          EXPECT_TRUE(!some || e % 3 == 0) << e;
        }
        listed += tiles.edges[k].size();
      }
      std::size_t owned = 0;  // every (listable) edge with both ends in one tile is listed
      for (Index e = 0; e < static_cast<Index>(m.edges()); ++e) {
        const Quad q = quad_of(m, e);
        owned += (!some || e % 3 == 0) && tiles.owner[q.p] == tiles.owner[q.q] && tiles.owner[q.p] != kTileBorder;
      }
      EXPECT_EQ(listed, owned);
      EXPECT_GT(listed, 0u);
    }
}

TEST(OptimizeGreedy, TilesOnTwoThreadsStillEndInALocalMinimum) {
  // ~60 k triangles: greedy descends tile by tile (14 tiles) on two threads, then the tiles' borders in
  // two halves, then the halves' border on one thread.
  Tin tin = test::random_terrain(30000, 73);
  OptMesh m = make_opt_mesh(tin, {}, {});
  const double floor = tie_floor(m);
  const double before = total_energy(tin, m.energy);
  SwapCounters counters;  // no trace: a trace forces one thread
  greedy(m, floor, counters, 2);
  EXPECT_GT(counters.swaps, 0u);
  EXPECT_LT(total_energy(tin, m.energy), before);
  std::size_t improving = 0;
  for (Index e = 0; e < static_cast<Index>(m.edges()); ++e) {
    const SwapEval ev = evaluate_swap(m, e);
    if (ev.allowed() && ev.delta < 0 && !is_tie(ev, floor)) ++improving;
  }
  EXPECT_EQ(improving, 0u);
  EXPECT_LT(cache_discrepancy(m), 1e-9);
  EXPECT_TRUE(validate(tin).ok);
  // Run again: the two-thread result does not depend on timing.
  Tin again = test::random_terrain(30000, 73);
  OptMesh m2 = make_opt_mesh(again, {}, {});
  SwapCounters c2;
  greedy(m2, tie_floor(m2), c2, 2);
  EXPECT_EQ(again.triangles, tin.triangles);
}

TEST(OptimizeGreedy, TraceIsDownhillOnAClosedMesh) {
  Tin tin = test::noisy_sphere(10, 0.03, 72);
  SwapRules rules;
  rules.terrain = false;
  OptMesh m = make_opt_mesh(tin, {}, rules);
  const GreedyRun g = run_greedy(m);
  check_greedy(m, g);
  const Validation v = validate(tin, {.terrain = false, .require_single_boundary = false});
  EXPECT_TRUE(v.ok) << first_problem(v);
}

TEST(OptimizeAnneal, SameSeedSameResultDifferentSeedDifferentResult) {
  const Tin tin = test::random_terrain(600, 81);
  OptimizeOptions o = options(Strategy::Anneal);
  o.seed = 7;
  OptimizeReport r1, r2, r3;
  const Tin a = run_checked(tin, o, &r1);
  const Tin b = run_checked(tin, o, &r2);
  o.seed = 8;
  const Tin c = run_checked(tin, o, &r3);
  EXPECT_TRUE(same_connectivity(a, b));
  EXPECT_EQ(r1.energy_after, r2.energy_after);
  EXPECT_EQ(r1.swaps, r2.swaps);
  EXPECT_FALSE(r1.restored_input);
  EXPECT_FALSE(r3.restored_input);
  EXPECT_FALSE(same_mesh(a, c));  // ~1200 triangles: two anneals never end in the same mesh
}

TEST(OptimizeAnneal, TwoRegionsAreDeterministicAndKeepTheInvariants) {
  // ~60 k triangles (~90 k edges): above the size where annealing splits the TIN over two threads.
  const Tin tin = test::random_terrain(30000, 83);
  OptimizeOptions o = options(Strategy::Anneal);
  o.max_levels = 4;  // a few levels exercise the split and its moving border; keep it quick
  o.chains = 1;
  OptimizeReport r1, r2, r3;
  const Tin a = run_checked(tin, o, &r1);  // run_checked asserts validity, vertices, boundary, tau
  const Tin b = run_checked(tin, o, &r2);
  EXPECT_EQ(r1.regions, 2);
  EXPECT_GT(r1.swaps, 0u);
  EXPECT_TRUE(same_connectivity(a, b));
  EXPECT_EQ(r1.energy_after, r2.energy_after);
  EXPECT_LT(r1.energy_after, r1.energy_before);
  o.threads = 1;
  run_checked(tin, o, &r3);
  EXPECT_EQ(r3.regions, 1);
}

TEST(OptimizeAnneal, ChainsKeepTheLowestEnergyWhateverTheThreads) {
  const Tin tin = test::random_terrain(600, 85);
  OptimizeOptions o = options(Strategy::Anneal);
  o.chains = 4;
  o.t0_factor = kColdStart;  // one start for all chains: chain 0 is then the one-chain run
  OptimizeReport r4, r4_one_thread, r1;
  const Tin a = run_checked(tin, o, &r4);
  o.threads = 1;  // the chains then run one after the other instead of two at a time
  const Tin b = run_checked(tin, o, &r4_one_thread);
  o.threads = 2;
  o.chains = 1;
  const Tin c = run_checked(tin, o, &r1);

  ASSERT_EQ(r4.chains, 4);
  ASSERT_EQ(r4.chain_energy.size(), 4u);
  const auto best = std::min_element(r4.chain_energy.begin(), r4.chain_energy.end());
  EXPECT_EQ(r4.chain, best - r4.chain_energy.begin());
  EXPECT_NEAR(r4.energy_after, *best, 1e-12 * *best);  // summed in another order
  EXPECT_GT(*std::max_element(r4.chain_energy.begin(), r4.chain_energy.end()), *best);  // the chains differ
  EXPECT_TRUE(same_connectivity(a, b));
  EXPECT_EQ(r4.chain_energy, r4_one_thread.chain_energy);
  // Chain 0 is the one-chain run, to the bit.
  EXPECT_EQ(r1.chains, 1);
  EXPECT_EQ(r1.chain_energy, std::vector<double>{r4.chain_energy[0]});
  EXPECT_LE(r4.energy_after, r1.energy_after);
  // The four chains keep chain 0's mesh exactly when chain 0 wins; the chains differ in F (above).
  EXPECT_EQ(same_connectivity(a, c), r4.chain == 0) << "chain " << r4.chain;
  // Automatic starts: several chains alternate hot (even) and cold (odd); a single chain is cold.
  const OptimizeOptions defaults;
  for (int k = 0; k < 4; ++k) {
    EXPECT_EQ(chain_start(defaults, k, 4).hot, k % 2 == 0) << k;
    EXPECT_EQ(chain_start(defaults, k, 4).t0_factor, k % 2 == 0 ? kHotStart : kColdStart) << k;
    EXPECT_FALSE(chain_start(o, k, 4).hot) << "a t0 factor of the user's applies to every chain";
  }
  EXPECT_FALSE(chain_start(defaults, 0, 1).hot);
  // Automatic: 4 chains for small TINs, one from 400 k triangles.
  OptimizeOptions automatic;
  EXPECT_EQ(effective_chains(automatic, 1000), 4);
  EXPECT_EQ(effective_chains(automatic, 200'000), 2);
  EXPECT_EQ(effective_chains(automatic, 1'000'000), 1);
}

TEST(Anneal, FirstTemperatureIsTheSameOnOneThreadAndOnTwo) {
  // Every edge evaluated once, a large TIN's two halves on two threads: the same uphill list, so the same
  // bits, for the cold start (median of all uphill changes) and the hot one (above the noise cut), and for
  // the paper's start (the most negative change).
  Tin tin = test::random_terrain(60000, 78);
  const OptMesh m = make_opt_mesh(tin, {}, {});
  ASSERT_TRUE(worth_two_threads(m.edges()));
  const double floor = tie_floor(m);
  for (const Schedule schedule : {Schedule::Adaptive, Schedule::Paper})
    for (const ChainStart start : {ChainStart{kColdStart, false}, ChainStart{kHotStart, true}}) {
      OptimizeOptions one, two;
      one.schedule = two.schedule = schedule;
      one.threads = 1;
      two.threads = 2;
      const double t1 = initial_temperature(m, one, start, floor);
      EXPECT_GT(t1, 0);
      EXPECT_EQ(t1, initial_temperature(m, two, start, floor)) << start.hot;
    }
}

TEST(OptimizeAnneal, NeverEndsAboveTheInput) {
  for (std::uint64_t seed : {1, 2, 3}) {
    const Tin tin = test::random_terrain(300, 90 + seed);
    for (Schedule schedule : {Schedule::Adaptive, Schedule::Paper}) {
      OptimizeOptions o = options(Strategy::Anneal, schedule);
      o.seed = seed;
      OptimizeReport rep;
      run_checked(tin, o, &rep);
      EXPECT_LE(rep.energy_after, rep.energy_before);
      // Random terrain is far from a local minimum: the annealing itself ends lower, not the fallback.
      EXPECT_FALSE(rep.restored_input) << "seed " << seed << ", " << to_string(schedule);
      EXPECT_LT(rep.energy_after, rep.energy_before);
      EXPECT_GT(rep.t0, 0.0);
      EXPECT_FALSE(rep.max_levels_hit);
      EXPECT_EQ(rep.log.size(), static_cast<std::size_t>(rep.levels));
    }
  }
}

TEST(OptimizeLocalMinimum, NothingChangesAndNothingIsRestored) {
  // At a greedy local minimum greedy makes no swap and the paper's annealing starts at T0 = 0 (no swap
  // lowers F, anneal.h). The report must then say F is unchanged and nothing restored.
  Tin tin = test::random_terrain(300, 62);
  optimize(tin, options(Strategy::Greedy));
  {
    OptimizeReport rep;
    const Tin out = run_checked(tin, options(Strategy::Greedy), &rep);
    EXPECT_EQ(rep.swaps, 0u);
    EXPECT_TRUE(same_mesh(tin, out));
    EXPECT_EQ(rep.energy_after, rep.energy_before) << "F changed although no swap was made: " << std::setprecision(17)
                                                    << rep.energy_before << " -> " << rep.energy_after;
  }
  {
    // The paper's schedule starts at T0 = -2 min dF = 0: nothing to do.
    OptimizeReport rep;
    const Tin out = run_checked(tin, options(Strategy::Anneal, Schedule::Paper), &rep);
    EXPECT_EQ(rep.t0, 0.0);
    EXPECT_EQ(rep.levels, 0);
    EXPECT_EQ(rep.swaps, 0u);
    EXPECT_TRUE(same_mesh(tin, out));
    EXPECT_FALSE(rep.restored_input) << "restored although nothing changed";
    EXPECT_EQ(rep.energy_after, rep.energy_before);
  }
  {
    // The adaptive schedule calibrates from uphill moves and climbs out of the local minimum to a lower
    // one by itself (measured F 863 against 899), without the fallback.
    OptimizeReport rep;
    const Tin out = run_checked(tin, options(Strategy::Anneal, Schedule::Adaptive), &rep);
    EXPECT_GT(rep.t0, 0.0);
    EXPECT_FALSE(rep.restored_input);
    EXPECT_LT(rep.energy_after, rep.energy_before);
    EXPECT_FALSE(same_mesh(tin, out));
  }
  {
    // One hot chain stopped after three levels ends above the local minimum: the input comes back exactly.
    OptimizeOptions o = options(Strategy::Anneal, Schedule::Adaptive);
    o.chains = 1;
    o.t0_factor = 100;
    o.max_levels = 3;
    OptimizeReport rep;
    const Tin out = run_checked(tin, o, &rep);
    ASSERT_TRUE(rep.restored_input);
    EXPECT_GT(rep.swaps, 0u);
    EXPECT_TRUE(same_connectivity(tin, out));
    EXPECT_EQ(rep.energy_after, rep.energy_before);
  }
}

TEST(OptimizeAnneal, ReportsTheLevelCap) {
  const Tin tin = test::random_terrain(500, 95);
  for (Schedule schedule : {Schedule::Paper, Schedule::Adaptive}) {
    OptimizeOptions o = options(Strategy::Anneal, schedule);
    o.max_levels = 2;
    OptimizeReport rep;
    run_checked(tin, o, &rep);
    EXPECT_TRUE(rep.max_levels_hit) << to_string(schedule);
    EXPECT_EQ(rep.levels, 2);
    EXPECT_EQ(rep.log.size(), 2u);
  }
}

TEST(OptimizeNone, LeavesTheMeshUnchanged) {
  const Tin tin = test::random_terrain(300, 101);
  OptimizeReport rep;
  const Tin out = run_checked(tin, options(Strategy::None), &rep);
  EXPECT_TRUE(same_mesh(tin, out));
  EXPECT_EQ(rep.swaps, 0u);
  EXPECT_EQ(rep.energy_after, rep.energy_before);
}

TEST(OptimizeNone, LeavesTheTinArraysIdentical) {
  // Nothing to do must mean nothing done: not even the triangles renumbered.
  const Tin tin = test::random_terrain(300, 102);
  Tin out = tin;
  optimize(out, options(Strategy::None));
  EXPECT_TRUE(same_vertices(tin, out));
  EXPECT_TRUE(tin.triangles == out.triangles) << "triangle table reordered";
  EXPECT_TRUE(tin.neighbours == out.neighbours) << "neighbour table reordered";
}

TEST(OptimizeLocked, LockedEdgesAreKept) {
  const Tin tin = test::random_terrain(400, 111);
  // Lock every other interior edge of the input, as vertex pairs in the input's numbering.
  OptimizeOptions o = options(Strategy::Greedy);
  std::set<test::EdgeKey> locked;
  int k = 0;
  for (const auto& [key, s] : test::edge_sides(tin))
    if (s.t1 != kNone && k++ % 2 == 0) {
      locked.insert(key);
      o.locked_edges.push_back({key.first, key.second});
    }
  for (Strategy s : {Strategy::Greedy, Strategy::Anneal}) {
    o.strategy = s;
    OptimizeReport rep;
    const Tin out = run_checked(tin, o, &rep);
    EXPECT_GT(rep.swaps, 0u);
    EXPECT_GT(rep.rejected[static_cast<int>(Rejection::Locked)], 0u);
    const std::set<test::EdgeKey> edges = test::all_edges(out);
    std::size_t lost = 0;
    for (const test::EdgeKey& e : locked) lost += edges.count(e) == 0;
    EXPECT_EQ(lost, 0u) << to_string(s);
  }
  // Every interior edge locked: nothing can move.
  o.locked_edges.clear();
  for (const auto& [key, s] : test::edge_sides(tin))
    if (s.t1 != kNone) o.locked_edges.push_back({key.second, key.first});
  OptimizeReport rep;
  const Tin out = run_checked(tin, o, &rep);
  EXPECT_TRUE(same_mesh(tin, out));
  EXPECT_EQ(rep.swaps, 0u);
  // A pair naming a vertex that does not exist is an error.
  o.locked_edges.push_back({0, static_cast<Index>(tin.vertices.size())});
  Tin copy = tin;
  EXPECT_THROW(optimize(copy, o), Error);
}

TEST(OptimizeOptionsCheck, InvalidOptionsThrow) {
  const Tin tin = test::random_terrain(100, 121);
  auto throws = [&](auto&& edit) {
    OptimizeOptions o = options(Strategy::Greedy);
    edit(o);
    Tin copy = tin;
    EXPECT_THROW(optimize(copy, o), Error);
    EXPECT_TRUE(same_mesh(copy, tin));
  };
  throws([](OptimizeOptions& o) { o.energy.gamma = 0.5; });
  throws([](OptimizeOptions& o) { o.cooling = 1.5; });
  throws([](OptimizeOptions& o) { o.rules.max_dihedral = 0; });
  throws([](OptimizeOptions& o) { o.rules.max_dihedral = 4.0; });  // above pi
  throws([](OptimizeOptions& o) { o.energy.gamma = std::nan(""); });
  throws([](OptimizeOptions& o) { o.chains = -1; });
  throws([](OptimizeOptions& o) { o.rules.min_thickness = 0.5; });
  throws([](OptimizeOptions& o) { o.rules.min_thickness = -0.01; });
  // The edges of the valid range are accepted.
  OptimizeOptions o = options(Strategy::Greedy);
  o.energy.gamma = 1.0;
  o.rules.max_dihedral = pi;
  Tin copy = tin;
  EXPECT_NO_THROW(optimize(copy, o));
}

}  // namespace
}  // namespace tinopt
