// End to end against analytic ground truth: the vertical RMSE of optimised TINs on the road and roof
// terrains of tools/terrains.h. The thresholds come from bench/quality.cpp (docs/optimizer.md) with margin.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <map>
#include <algorithm>
#include <vector>

#include "triangulate/delaunay.h"
#include "optimize/optimize.h"
#include "optimize/pilot.h"
#include "terrains.h"
#include "io/text_reader.h"
#include "core/tin_sample.h"
#include "core/validate.h"
#include "mesh_fixtures.h"
#include "truth_rmse.h"

namespace tinopt {
namespace {

Tin optimised(const Tin& delaunay, Strategy strategy, double gamma, std::uint64_t seed = 1,
              double min_thickness = SwapRules{}.min_thickness) {
  Tin tin = delaunay;
  OptimizeOptions o;
  o.strategy = strategy;
  o.rules.min_thickness = min_thickness;
  o.energy.gamma = gamma;
  o.seed = seed;
  optimize(tin, o);
  EXPECT_TRUE(validate(tin).ok);
  return tin;
}

TEST(TruthRoad, AnnealingRecoversTheRoadOfTestdata) {
  const terrains::RoadParams p;  // testdata/road.xyz is RoadParams{} sampled with kRoadSampling
  const Tin delaunay = triangulate(read_text_points(std::string(TINOPT_SOURCE_DIR) + "/testdata/road.xyz", {}).points).tin;
  const Rmse d = road_rmse(delaunay, p);
  const Rmse a = road_rmse(optimised(delaunay, Strategy::Anneal, 4), p);
  // Measured (docs/optimizer.md, "Quality"; overall from bench/tinopt_quality): Delaunay 11.1 mm overall, 36.6 mm
  // near creases; annealed 4.7 and 2.78 (2.75-2.88 over seeds 1-3).
  EXPECT_LT(a.near, 0.2 * d.near);
  EXPECT_LT(a.all, 0.6 * d.all);
}

TEST(TruthRoad, OnAFinerRoadAnnealingBeatsGreedy) {
  const terrains::RoadParams p;
  terrains::SampleParams s = terrains::kRoadSampling;
  s.n_random = 15000;  // random points 3x denser than the crease points: Delaunay cuts most creases
  const Tin delaunay = triangulate(terrains::sample_road(p, s)).tin;
  const Rmse d = road_rmse(delaunay, p);
  const Rmse g = road_rmse(optimised(delaunay, Strategy::Greedy, 4), p);
  // Annealing is a random search: judge its typical result, the median of three seeds.
  std::vector<Rmse> runs;
  for (std::uint64_t seed : {1, 2, 3}) runs.push_back(road_rmse(optimised(delaunay, Strategy::Anneal, 4, seed), p));
  std::sort(runs.begin(), runs.end(), [](const Rmse& x, const Rmse& y) { return x.near < y.near; });
  const Rmse a = runs[1];
  // Measured (docs/optimizer.md, "Quality"): Delaunay 50.2 mm near creases, greedy 6.91 (stuck), annealed
  // median 1.10 (1.08-1.11 over seeds 1-3).
  EXPECT_LT(g.near, 0.25 * d.near);
  EXPECT_LT(a.near, 0.1 * d.near);
  EXPECT_LT(a.near, 0.7 * g.near);
  EXPECT_LT(a.all, g.all);
}

// Median near-crease result of default annealing over seeds 1-3.
template <class Measure>
Rmse median_of_three_seeds(const Tin& delaunay, Measure measure, double min_thickness = SwapRules{}.min_thickness) {
  std::vector<Rmse> runs;
  for (std::uint64_t seed : {1, 2, 3})
    runs.push_back(measure(optimised(delaunay, Strategy::Anneal, 4, seed, min_thickness)));
  std::sort(runs.begin(), runs.end(), [](const Rmse& x, const Rmse& y) { return x.near < y.near; });
  return runs[1];
}

TEST(TruthRoad, OnASparseRoadThinTrianglesMustNotBeCreated) {
  const terrains::RoadParams p;
  terrains::SampleParams s = terrains::kRoadSampling;
  s.n_random = 1500;  // random points 5 m apart, crease points 3 m apart
  const Tin delaunay = triangulate(terrains::sample_road(p, s)).tin;
  auto measure = [&](const Tin& tin) { return road_rmse(tin, p); };
  const Rmse d = measure(delaunay);
  const Rmse a = median_of_three_seeds(delaunay, measure);
  const Rmse paper = median_of_three_seeds(delaunay, measure, 0);  // thin triangles allowed
  // Measured (docs/optimizer.md, "Quality"): Delaunay 18.2 mm near creases, the default 4.86 (4.82-5.06); 9.6
  // when thin triangles may be created (against 4.7 before the hot chains): long edges then skip crease
  // points, which the 1/gamma root rewards.
  EXPECT_LT(a.near, 0.3 * d.near);
  EXPECT_GT(paper.near, 1.5 * a.near);
}

TEST(TruthRoad, OnTheGentleRoadGammaFourIsNeeded) {
  terrains::RoadParams p;
  p.z_scale = 0.1;  // all dihedral angles small: the case the paper's gamma exists for
  terrains::SampleParams s = terrains::kRoadSampling;
  s.n_random = 15000;
  const Tin delaunay = triangulate(terrains::sample_road(p, s)).tin;
  const Rmse d = road_rmse(delaunay, p);
  const Rmse g1 = road_rmse(optimised(delaunay, Strategy::Anneal, 1), p);
  const Rmse g4 = road_rmse(optimised(delaunay, Strategy::Anneal, 4), p);
  // Measured (docs/optimizer.md, "Quality"): Delaunay 5.02 mm near creases, gamma 1 2.74, gamma 4 0.108
  // (0.106-0.109 over seeds 1-3).
  EXPECT_GT(g1.near, 0.3 * d.near);
  EXPECT_LT(g4.near, 0.15 * d.near);
  EXPECT_LT(g4.near, 0.3 * g1.near);
}

TEST(TruthRoad, TheTrueCreasesAsBreaklinesBeatTheOptimiserAlone) {
  // Lidar-like: random points only, none on a crease (the sampled crease points are taken out); the four
  // crease lines, with their exact heights every 3 m, are given as 3D breaklines.
  const terrains::RoadParams p;
  terrains::SampleParams s = terrains::kRoadSampling;
  s.n_random = 6000;
  std::vector<Vec3> points = terrains::sample_road(p, s);
  std::erase_if(points, [&](const Vec3& q) { return terrains::distance_to_crease(p, q.x, q.y) < 0.05; });
  Constraints c;
  for (const terrains::RoadCreaseLine& l : terrains::road_crease_lines(p, 3.0)) c.breaklines.push_back({l.points, true, "crease"});
  const TriangulateResult plain = triangulate(points), constrained = triangulate(points, c);
  Validation v = validate(constrained.tin);
  ASSERT_TRUE(v.ok) << (v.problems.empty() ? "" : v.problems.front());
  for (const ConstraintLine& l : c.breaklines) EXPECT_EQ(test::chain_problem(constrained, l.points), "");

  OptimizeOptions o;
  o.locked_edges = constrained.constrained_edges;
  TriangulateResult optimised_constrained = constrained;
  const OptimizeReport report = optimize(optimised_constrained.tin, o);
  v = validate(optimised_constrained.tin);
  ASSERT_TRUE(v.ok) << (v.problems.empty() ? "" : v.problems.front());
  EXPECT_GT(report.rejected[static_cast<std::size_t>(Rejection::Locked)], 0u);  // the optimiser wanted some
  for (const ConstraintLine& l : c.breaklines) EXPECT_EQ(test::chain_problem(optimised_constrained, l.points), "");

  const Rmse unconstrained = road_rmse(optimised(plain.tin, Strategy::Anneal, 4), p);
  const Rmse with_lines = road_rmse(optimised_constrained.tin, p);
  // Measured: optimised alone 99 mm near the creases (27 mm overall), it has no point on them to join;
  // with the breaklines 1.8 mm (3.6 mm), as the constrained TIN before optimisation.
  EXPECT_LT(with_lines.near, 0.05 * unconstrained.near) << unconstrained.near << " " << with_lines.near;
  EXPECT_LT(with_lines.all, 0.3 * unconstrained.all);
}

// Lidar-like: random points at 0.5 per m², none on the creases (bench/quality.cpp "road, lidar random",
// on a quarter of its area). The hot-start chains are what reach the creases here.
TEST(TruthLidar, HotAndColdChainsBeatColdStartsOnARoadWithoutCreasePoints) {
  terrains::RoadParams p;
  p.size_x = p.size_y = 100;
  const terrains::Extent e = terrains::extent(p);
  const auto truth = [&](double x, double y) { return terrains::road_height(p, x, y); };
  const auto crease = [&](double x, double y) { return terrains::distance_to_crease(p, x, y); };
  const Tin delaunay =
      triangulate(terrains::sample_lidar(e, 5000, terrains::LidarPattern::Random, 11, truth)).tin;
  auto run = [&](double t0_factor) {
    Tin tin = delaunay;
    OptimizeOptions o;
    o.t0_factor = t0_factor;
    optimize(tin, o);
    EXPECT_TRUE(validate(tin).ok);
    return rmse(tin, e, truth, crease, false).near;
  };
  const double d = rmse(delaunay, e, truth, crease, false).near, cold = run(kColdStart), def = run(0);
  EXPECT_LT(def, 0.8 * d);
  EXPECT_LT(def, 0.97 * cold) << "default " << def << ", cold starts only " << cold << ", Delaunay " << d;
}

// A TIN of more than 200 k triangles anneals one chain, whose start a pilot chooses (optimize/pilot.h). On
// dense lidar of the road it must start hot: bench/quality.cpp "road, lidar random, large" gives 4.85 mm
// near the creases against 7.59 for the cold start (measured here on half the density: 7.3 mm against 13.3).
TEST(TruthLidar, OneChainOnALargeRoadStartsHotAsItsPilotFinds) {
  const terrains::RoadParams p;
  const terrains::Extent e = terrains::extent(p);
  const auto truth = [&](double x, double y) { return terrains::road_height(p, x, y); };
  const auto crease = [&](double x, double y) { return terrains::distance_to_crease(p, x, y); };
  const Tin delaunay =
      triangulate(terrains::sample_lidar(e, 101000, terrains::LidarPattern::Random, 11, truth)).tin;
  ASSERT_GT(delaunay.triangles.size(), 200'000u);
  auto run = [&](double t0_factor, OptimizeReport& r) {
    Tin tin = delaunay;
    OptimizeOptions o;
    o.t0_factor = t0_factor;
    r = optimize(tin, o);
    EXPECT_TRUE(validate(tin).ok);
    return rmse(tin, e, truth, crease, false).near;
  };
  OptimizeReport def, cold;
  const double near = run(0, def), near_cold = run(kColdStart, cold);
  EXPECT_EQ(def.chains, 1);
  EXPECT_EQ(def.pilot.windows, kPilotWindows);
  EXPECT_EQ(def.pilot.start, PilotStart::Hot);
  EXPECT_EQ(def.pilot.spread, kPilotWindows);
  EXPECT_EQ(def.t0_factor, kPilotHotStart);
  EXPECT_GT(def.t0, 50 * cold.t0);  // the chain itself started hot
  EXPECT_EQ(cold.pilot.windows, 0);  // a start of the user's own: no pilot
  EXPECT_LT(near, 0.8 * near_cold) << "default " << near << ", cold start " << near_cold;
}

// A town of n x n testdata roofs (terrains::sample_town): its Delaunay TIN and the near-crease RMSE of a TIN.
struct Town {
  terrains::RoofParams p;
  int n;
  Tin delaunay;
  explicit Town(int roofs) : n(roofs), delaunay(triangulate(terrains::sample_town(p, roofs)).tin) {}
  double near(const Tin& tin) const {
    const auto truth = [&](double x, double y) { return terrains::roof_height(terrains::town_cell(p, n, x, y), x, y); };
    const auto crease = [&](double x, double y) { return terrains::distance_to_crease(terrains::town_cell(p, n, x, y), x, y); };
    return rmse(tin, terrains::town_extent(p, n), truth, crease, false).near;
  }
};

// The counterpart: a town of 100 testdata roofs (265 k triangles), broad planar facets sampled sparsely,
// where a hot start scrambles the facets and one cold chain, nearly frozen there, cuts a crease on some
// roofs (bench/quality.cpp: 18.6 mm near the creases hot, 8.4 cold, 3.99 greedy, Delaunay 25.6). The
// pilot's windows show that annealing does no better than greedy descent, which the TIN then gets
// (measured here: 4.3 mm, against 9.0 for one cold chain).
TEST(TruthTown, ATownOfSparseRoofsGetsGreedyDescentAsItsPilotFinds) {
  const Town town(10);
  const Tin& delaunay = town.delaunay;
  ASSERT_GT(delaunay.triangles.size(), 200'000u);
  Tin tin = delaunay, cold = delaunay;
  const OptimizeReport r = optimize(tin, OptimizeOptions{});
  EXPECT_TRUE(validate(tin).ok);
  EXPECT_EQ(r.pilot.windows, kPilotWindows);
  EXPECT_EQ(r.pilot.start, PilotStart::Greedy)
      << "hot " << r.pilot.energy_hot << ", cold " << r.pilot.energy_cold << ", greedy " << r.pilot.energy_greedy;
  EXPECT_EQ(r.pilot.spread, kPilotWindows);
  EXPECT_GT(r.pilot.energy_spread_greedy, 0);
  EXPECT_EQ(r.levels, 0);
  EXPECT_GT(r.swaps, 0u);
  OptimizeOptions o;
  o.t0_factor = kColdStart;
  optimize(cold, o);
  const double near = town.near(tin), d = town.near(delaunay), near_cold = town.near(cold);
  // 0.167 of Delaunay's; greedy that settled the tiles' borders in runs of nearby edges cut a crease (0.191).
  EXPECT_LT(near, 0.18 * d) << "default " << near << ", Delaunay " << d;
  EXPECT_LT(near, 0.7 * near_cold) << "default " << near << ", one cold chain " << near_cold;
}

// A small town of 3 x 3 testdata roofs (24 k triangles) gets four chains, and each used to cut a crease on
// some roof (bench/quality.cpp: 2.51 mm near the creases in the median seed, 3.68 in the worst). Greedy
// descent from the input competes, ends below them all, and is exact on every roof, for every seed.
TEST(TruthTown, ASmallTownKeepsGreedyDescentWhereItEndsBelowEveryChain) {
  const Town town(3);
  const Tin& delaunay = town.delaunay;
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    Tin tin = delaunay;
    OptimizeOptions o;
    o.seed = seed;
    const OptimizeReport r = optimize(tin, o);
    EXPECT_TRUE(validate(tin).ok);
    EXPECT_EQ(r.chains, 4);
    EXPECT_TRUE(r.greedy_candidate);
    EXPECT_LE(r.energy_after, *std::min_element(r.chain_energy.begin(), r.chain_energy.end()) * (1 + 1e-12));
    EXPECT_LT(town.near(tin), 1e-6) << "seed " << seed << ", greedy kept " << r.greedy_kept;
  }
}

TEST(TruthRoof, PiecewisePlanarRoofIsRecoveredExactly) {
  const terrains::RoofParams p;
  const Tin delaunay = triangulate(read_text_points(std::string(TINOPT_SOURCE_DIR) + "/testdata/roof.xyz", {}).points).tin;
  auto roof = [&](const Tin& tin) {
    return rmse(
        tin, terrains::extent(p), [&](double x, double y) { return terrains::roof_height(p, x, y); },
        [&](double x, double y) { return terrains::distance_to_crease(p, x, y); });
  };
  const Rmse d = roof(delaunay);
  EXPECT_GT(d.near, 0.01);  // Delaunay cuts the hips and eaves by centimetres
  for (Strategy s : {Strategy::Anneal, Strategy::Greedy}) {
    const Rmse r = roof(optimised(delaunay, s, 4));
    EXPECT_LT(r.all, 1e-6) << to_string(s);  // every triangle inside one facet: exact to rounding
  }
}

TEST(TruthRoof, DenseRoofIsRecoveredExactlyByMostSeedsAndNearlyByAll) {
  const terrains::RoofParams p;
  terrains::SampleParams s = terrains::kRoofSampling;
  s.n_random = 4000;
  const Tin delaunay = triangulate(terrains::sample_roof(p, s)).tin;
  // One chain ends exact in about 40 % of seeds; otherwise one crease short (F 0.3 % above the exact
  // roof's) or, in about 5 %, in a state 0.06 % below it that cuts one corner by millimetres. The best of
  // the default four chains is exact for 5 of seeds 1-9 (docs/optimizer.md, "Quality").
  int exact = 0;
  double exact_f = 0;
  std::vector<double> f;
  for (std::uint64_t seed = 1; seed <= 9; ++seed) {
    Tin tin = delaunay;
    OptimizeOptions o;
    o.seed = seed;
    f.push_back(optimize(tin, o).energy_after);
    EXPECT_TRUE(validate(tin).ok);
    const Rmse r = rmse(
        tin, terrains::extent(p), [&](double x, double y) { return terrains::roof_height(p, x, y); },
        [&](double x, double y) { return terrains::distance_to_crease(p, x, y); });
    if (r.all < 1e-6) ++exact, exact_f = f.back();
  }
  EXPECT_GE(exact, 4);
  for (std::size_t k = 0; k < f.size(); ++k) EXPECT_LT(f[k], 1.0035 * exact_f) << "seed " << k + 1;
}

}  // namespace
}  // namespace tinopt

namespace tinopt {
namespace {

// A closed cube of side n with every face an n x n grid of squares split into two triangles, outward.
Tin grid_cube(int n) {
  Tin tin;
  std::map<std::array<int, 3>, Index> id;
  auto vertex = [&](std::array<int, 3> c) {
    const auto [it, fresh] = id.try_emplace(c, static_cast<Index>(tin.vertices.size()));
    if (fresh) tin.vertices.push_back({double(c[0]), double(c[1]), double(c[2])});
    return it->second;
  };
  // Each face: origin and two axes whose cross product points outward.
  const std::array<std::array<std::array<int, 3>, 3>, 6> faces = {{
      {{{0, 0, 0}, {0, 0, 1}, {0, 1, 0}}}, {{{n, 0, 0}, {0, 1, 0}, {0, 0, 1}}},
      {{{0, 0, 0}, {1, 0, 0}, {0, 0, 1}}}, {{{0, n, 0}, {0, 0, 1}, {1, 0, 0}}},
      {{{0, 0, 0}, {0, 1, 0}, {1, 0, 0}}}, {{{0, 0, n}, {1, 0, 0}, {0, 1, 0}}},
  }};
  for (const auto& [o, u, v] : faces)
    for (int a = 0; a < n; ++a)
      for (int b = 0; b < n; ++b) {
        auto p = [&](int da, int db) {
          return vertex({o[0] + (a + da) * u[0] + (b + db) * v[0], o[1] + (a + da) * u[1] + (b + db) * v[1],
                         o[2] + (a + da) * u[2] + (b + db) * v[2]});
        };
        const Index p00 = p(0, 0), p10 = p(1, 0), p11 = p(1, 1), p01 = p(0, 1);
        tin.triangles.push_back({p00, p10, p11});
        tin.triangles.push_back({p00, p11, p01});
      }
  build_neighbours(tin, "cube");
  return tin;
}

// Edges along the cube's 12 sharp edges: both ends share two extreme coordinates.
std::size_t crease_edges(const Tin& tin, int n) {
  std::size_t count = 0;
  for (std::size_t t = 0; t < tin.triangles.size(); ++t)
    for (Index i = 0; i < 3; ++i) {
      const Index nb = tin.neighbours[t][i];
      if (nb < static_cast<Index>(t)) continue;  // each edge once
      const Vec3 &a = tin.vertices[tin.triangles[t][next3(i)]], &b = tin.vertices[tin.triangles[t][prev3(i)]];
      int shared = 0;
      for (double Vec3::*c : {&Vec3::x, &Vec3::y, &Vec3::z})
        shared += a.*c == b.*c && (a.*c == 0 || a.*c == n);
      count += shared >= 2;
    }
  return count;
}

TEST(TruthGeneral, AnnealingRecoversTheCubeEdgesAfterRandomSwaps) {
  const int n = 8;
  Tin tin = grid_cube(n);
  const std::size_t creases = crease_edges(tin, n);
  ASSERT_EQ(creases, 12u * n);
  OptimizeOptions o;
  o.rules.terrain = false;
  o.strategy = Strategy::Randomize;
  o.random_swaps = 3 * tin.triangles.size();
  optimize(tin, o);
  const std::size_t corrupted = crease_edges(tin, n);
  EXPECT_LT(corrupted, creases * 3 / 4);  // the corruption really cut the sharp edges

  o.strategy = Strategy::Anneal;
  o.energy.gamma = 2;  // the paper's choice for a general mesh (the bunny)
  optimize(tin, o);
  const Validation v = validate(tin, {.terrain = false, .require_single_boundary = false});
  EXPECT_TRUE(v.ok) << (v.problems.empty() ? "" : v.problems.front());
  EXPECT_EQ(v.euler, 2);
  EXPECT_GE(crease_edges(tin, n), creases * 9 / 10) << "corrupted: " << corrupted;
}

}  // namespace
}  // namespace tinopt
