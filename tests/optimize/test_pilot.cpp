// The pilot that chooses a single annealing chain's start (optimize/pilot.h). Its effect on quality is
// tested against the analytic truth in test_truth.cpp (TruthLidar, TruthTown).
#include <gtest/gtest.h>

#include <algorithm>

#include "core/reorder.h"
#include "optimize/optimize.h"
#include "optimize/pilot.h"
#include "terrains.h"
#include "triangulate/delaunay.h"

namespace tinopt {
namespace {

// A lidar-like road (no points on its creases), put in Hilbert order as the optimiser has it.
struct HilbertRoad {
  Tin original, tin;
  Reordering order;
  HilbertRoad() {
    terrains::RoadParams p;
    p.size_x = p.size_y = 100;
    original = triangulate(terrains::sample_lidar(terrains::extent(p), 12000, terrains::LidarPattern::Random, 4,
                                                  [&](double x, double y) { return terrains::road_height(p, x, y); }))
                   .tin;
    tin = original;
    order = reorder_for_locality(tin);
  }
};

TEST(Pilot, RunsForOneAnnealingChainWithAnAutomaticStartOnly) {
  const OptimizeOptions d;
  EXPECT_TRUE(wants_pilot(d, kPilotMinTriangles));
  EXPECT_FALSE(wants_pilot(d, kPilotMinTriangles - 1));  // hot and cold chains run side by side there
  OptimizeOptions o = d;
  o.chains = 1;
  EXPECT_TRUE(wants_pilot(o, kPilotMinTriangles));
  o.chains = 2;
  EXPECT_FALSE(wants_pilot(o, 10 * kPilotMinTriangles));
  o = d;
  o.t0_factor = kColdStart;
  EXPECT_FALSE(wants_pilot(o, kPilotMinTriangles));
  o = d;
  o.schedule = Schedule::Paper;
  EXPECT_FALSE(wants_pilot(o, kPilotMinTriangles));
  o = d;
  o.strategy = Strategy::Greedy;
  EXPECT_FALSE(wants_pilot(o, kPilotMinTriangles));
  // The pilot's answer sets a single chain's start, and only that.
  EXPECT_EQ(chain_start(d, 0, 1, true).t0_factor, kPilotHotStart);  // hotter than among several chains
  EXPECT_TRUE(chain_start(d, 0, 1, true).hot);
  EXPECT_EQ(chain_start(d, 0, 2, true).t0_factor, kHotStart);
  o = d;
  o.hot_factor = kPilotHotStart;  // the pilot's windows: the single chain's hot start, among two chains
  EXPECT_EQ(chain_start(o, 0, 2).t0_factor, kPilotHotStart);
  EXPECT_EQ(chain_start(o, 1, 2).t0_factor, kColdStart);
  EXPECT_EQ(chain_start(d, 0, 1, false).t0_factor, kColdStart);
  EXPECT_EQ(chain_start(d, 1, 2, true).t0_factor, kColdStart);
}

TEST(Pilot, PrefersTheHotStartOnLidarRoadsAndGivesTheSameOnOneThreadAndTwo) {
  const HilbertRoad r;
  OptimizeOptions o;
  const PilotReport p = run_pilot(r.tin, r.order.old_vertex, o);
  EXPECT_EQ(p.windows, kPilotWindows);
  // 24 k triangles: the shortest window, a whole number of them.
  EXPECT_EQ(p.triangles, kPilotWindows * kPilotWindowMin);
  EXPECT_EQ(p.start, PilotStart::Hot) << "hot " << p.energy_hot << ", cold " << p.energy_cold << ", greedy "
                                      << p.energy_greedy;
  EXPECT_LT(p.energy_hot, (1 - kPilotMargin) * p.energy_cold);
  EXPECT_LT(p.energy_hot, (1 - kPilotMargin) * p.energy_greedy);  // annealing pays here
  o.threads = 1;
  const PilotReport one = run_pilot(r.tin, r.order.old_vertex, o);
  EXPECT_EQ(one.energy_hot, p.energy_hot);
  EXPECT_EQ(one.energy_cold, p.energy_cold);
  EXPECT_EQ(one.energy_greedy, p.energy_greedy);
  o.seed = 2;
  EXPECT_NE(run_pilot(r.tin, r.order.old_vertex, o).energy_cold, p.energy_cold);  // the seed reaches the windows
}

TEST(Pilot, AnnealsWhereItBeatsGreedyOnTheRoughestWindowsOrOnTheSpreadOnes) {
  PilotReport p;
  p.energy_hot = 100, p.energy_cold = 100, p.energy_greedy = 100;  // rough windows: annealing does no better
  p.energy_spread_cold = 50, p.energy_spread_greedy = 50;           // nor elsewhere
  EXPECT_EQ(pilot_choice(p), PilotStart::Greedy);
  p.energy_spread_cold = 49;  // 2 % below greedy elsewhere: anneal, cold as the rough windows say
  EXPECT_EQ(pilot_choice(p), PilotStart::Cold);
  p.energy_spread_cold = 49.8;  // 0.4 %: within the margin
  EXPECT_EQ(pilot_choice(p), PilotStart::Greedy);
  p.energy_hot = 98;  // 2 % below both on the rough windows: hot
  EXPECT_EQ(pilot_choice(p), PilotStart::Hot);
  p.energy_hot = 100, p.energy_cold = 98;
  EXPECT_EQ(pilot_choice(p), PilotStart::Cold);
  p.energy_spread_cold = p.energy_spread_greedy = 0;  // no spread windows (a small TIN), or flat ones
  p.energy_cold = 99.5;
  EXPECT_EQ(pilot_choice(p), PilotStart::Greedy);
}

TEST(Pilot, KeepsTheLockedEdgesOfTheCallersNumbering) {
  const HilbertRoad r;
  OptimizeOptions o;
  for (const Triangle& t : r.original.triangles)  // every edge, in the numbering before the reordering
    for (Index i = 0; i < 3; ++i) o.locked_edges.push_back({t[i], t[next3(i)]});
  const PilotReport p = run_pilot(r.tin, r.order.old_vertex, o);
  EXPECT_GT(p.energy_cold, 0);
  EXPECT_EQ(p.energy_hot, p.energy_cold);  // nothing could move in either chain
  EXPECT_NEAR(p.energy_greedy, p.energy_cold, 1e-12 * p.energy_cold);  // a table's exact sum against a plain one
  EXPECT_EQ(p.start, PilotStart::Greedy);  // annealing cannot do better than greedy there
}

}  // namespace
}  // namespace tinopt
