#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <numbers>
#include <sstream>

#include "mesh_fixtures.h"
#include "optimize/optimize.h"
#include "optimize/swap.h"
#include "core/validate.h"

namespace tinopt {
namespace {

using std::numbers::pi;

const EnergyParams kEnergies[] = {{EnergyKind::Cosine, 1.0},
                                  {EnergyKind::Cosine, 4.0},
                                  {EnergyKind::Angle, 1.0},
                                  {EnergyKind::Angle, 2.5},
                                  {EnergyKind::Curvature, 1.0}};

std::string describe(const EnergyParams& ep) {
  return std::string(to_string(ep.kind)) + " gamma " + std::to_string(ep.gamma);
}

const ValidateOptions kClosed{.terrain = false, .require_single_boundary = false};

SwapRules general_rules() {
  SwapRules r;
  r.terrain = false;
  return r;
}

std::string first_problem(const Validation& v) { return v.problems.empty() ? "" : v.problems.front(); }

// Interior edge id joining a and b, or kNone.
Index find_edge(const OptMesh& m, Index a, Index b) {
  for (Index e = 0; e < static_cast<Index>(m.edges()); ++e) {
    const Quad q = quad_of(m, e);
    if (test::edge_key(q.p, q.q) == test::edge_key(a, b)) return e;
  }
  return kNone;
}

// Evaluation with the valence and dihedral rules switched off, so that the energy change of a swap the
// rules forbid (typically the undo of a swap that left p at valence 3) can still be compared.
SwapEval evaluate_unruled(OptMesh& m, Index e) {
  const Quad q = quad_of(m, e);
  const double gap2 = m.gap2_max;
  m.gap2_max = 5;  // above the largest |n0 - n1|^2 = 4
  m.valence[q.p] += 100;
  m.valence[q.q] += 100;
  const SwapEval ev = evaluate_swap(m, e);
  m.valence[q.p] -= 100;
  m.valence[q.q] -= 100;
  m.gap2_max = gap2;
  return ev;
}

// Collects the first few failures of a property loop as one message instead of thousands of lines.
struct Failures {
  int count = 0;
  std::ostringstream first;
  void add(const std::string& what) {
    if (count++ < 5) first << what << "\n";
  }
};

struct SwapStats {
  int swaps = 0, global_checks = 0, undo_checks = 0;
};

// Random allowed swaps on `tin`; checks every `check_every`-th delta against the global functional and
// every swap's undo delta, then the caches and the mesh.
SwapStats check_random_swaps(Tin tin, const EnergyParams& ep, const SwapRules& rules, const ValidateOptions& vopt,
                             int swaps, int check_every, std::uint64_t seed) {
  OptMesh m = make_opt_mesh(tin, ep, rules);
  test::Rng rng(seed);
  const bool exact = ep.kind != EnergyKind::Curvature;
  SwapStats st;
  Failures global, undo, diag;
  double known_f = total_energy(tin, ep);  // F of the current state when `known`, saving one global pass
  bool known = true;
  const double f_scale = std::max(known_f, 1e-300);
  for (int tries = 0; st.swaps < swaps && tries < 200 * swaps; ++tries) {
    const Index e = static_cast<Index>(rng.next() % m.edges());
    const SwapEval ev = evaluate_swap(m, e);
    if (!ev.allowed()) continue;
    const bool check = st.swaps % check_every == 0;
    const double f0 = check ? (known ? known_f : total_energy(tin, ep)) : 0.0;
    const Quad before = quad_of(m, e);
    apply_swap(m, e, ev);
    ++st.swaps;
    const Quad after = quad_of(m, e);
    if (test::edge_key(after.p, after.q) != test::edge_key(before.r, before.s))
      diag.add("edge " + std::to_string(e) + " is not r-s after its swap");
    if (check) {
      const double f1 = total_energy(tin, ep);
      const double err = std::fabs(ev.delta - (f1 - f0));
      if (!(err <= 1e-9 * f_scale)) {
        std::ostringstream os;
        os.precision(17);
        os << "swap " << st.swaps << " edge " << e << ": delta " << ev.delta << ", global " << f1 - f0;
        global.add(os.str());
      }
      ++st.global_checks;
      known_f = f1;
      known = true;
    } else {
      known = false;
    }
    SwapEval back = evaluate_swap(m, e);
    if (!back.allowed()) back = evaluate_unruled(m, e);
    if (back.allowed()) {
      ++st.undo_checks;
      const bool ok = exact ? back.delta == -ev.delta
                            : std::fabs(back.delta + ev.delta) <= 1e-12 * (ev.scale + back.scale);
      if (!ok) {
        std::ostringstream os;
        os.precision(17);
        os << "swap " << st.swaps << " edge " << e << ": delta " << ev.delta << ", undo " << back.delta;
        undo.add(os.str());
      }
    }
  }
  EXPECT_EQ(st.swaps, swaps) << "too few allowed swaps";
  EXPECT_EQ(global.count, 0) << global.first.str();
  EXPECT_EQ(undo.count, 0) << undo.first.str();
  EXPECT_EQ(diag.count, 0) << diag.first.str();
  EXPECT_LT(cache_discrepancy(m), 1e-9);
  const double f = total_energy(tin, ep);
  EXPECT_NEAR(cached_energy(m), f, 1e-9 * std::max(f, f_scale));
  const Validation v = validate(tin, vopt);
  EXPECT_TRUE(v.ok) << first_problem(v);
  return st;
}

TEST(SwapProperty, DeltaIsExactOnRandomTerrain) {
  struct Case {
    std::size_t points;
    std::uint64_t seed;
    int swaps, check_every;
  };
  const Case cases[] = {{300, 1, 300, 1}, {1000, 2, 400, 2}, {2500, 3, 400, 4}};
  int total = 0;
  for (const Case& c : cases) {
    const Tin tin = test::random_terrain(c.points, c.seed);
    for (const EnergyParams& ep : kEnergies) {
      SCOPED_TRACE(std::to_string(c.points) + " points, " + describe(ep));
      const SwapStats st = check_random_swaps(tin, ep, {}, {}, c.swaps, c.check_every, c.seed * 7 + 1);
      EXPECT_GE(st.global_checks, 100);
      EXPECT_GE(st.undo_checks, c.swaps * 9 / 10);  // only an undo onto a degenerate face is not compared
      total += st.swaps;
    }
  }
  EXPECT_GE(total, 5000);
}

TEST(SwapProperty, DeltaIsExactOnClosedMeshes) {
  struct Case {
    int k;
    double noise;
    std::uint64_t seed;
    int swaps, check_every;
  };
  const Case cases[] = {{6, 0.05, 4, 300, 1}, {12, 0.02, 5, 400, 2}};
  for (const Case& c : cases) {
    const Tin tin = test::noisy_sphere(c.k, c.noise, c.seed);
    ASSERT_TRUE(validate(tin, kClosed).ok);
    ASSERT_EQ(test::boundary_edges(tin).size(), 0u);
    for (const EnergyParams& ep : kEnergies) {
      SCOPED_TRACE("sphere k " + std::to_string(c.k) + ", " + describe(ep));
      const SwapStats st = check_random_swaps(tin, ep, general_rules(), kClosed, c.swaps, c.check_every, c.seed);
      EXPECT_GE(st.global_checks, 150);
      EXPECT_GE(st.undo_checks, c.swaps * 9 / 10);
    }
  }
}

// After each random swap, every edge outside collect_affected_edges must evaluate exactly as before.
void check_affected_edges(Tin tin, const EnergyParams& ep, const SwapRules& rules, int swaps, std::uint64_t seed) {
  OptMesh m = make_opt_mesh(tin, ep, rules);
  const Index ne = static_cast<Index>(m.edges());
  auto evaluate_all = [&] {
    std::vector<SwapEval> all(ne);
    for (Index e = 0; e < ne; ++e) all[e] = evaluate_swap(m, e);
    return all;
  };
  std::vector<SwapEval> before = evaluate_all();
  test::Rng rng(seed);
  Failures missed;
  std::vector<Index> affected;
  int done = 0, valence_crossings = 0, kept_rejections = 0;
  for (int tries = 0; done < swaps && tries < 200 * swaps; ++tries) {
    const Index e = static_cast<Index>(rng.next() % ne);
    if (!before[e].allowed()) continue;
    const Quad q = quad_of(m, e);
    apply_swap(m, e, before[e]);
    ++done;
    if (m.valence[q.r] == 4 || m.valence[q.s] == 4 || m.valence[q.p] == 3 || m.valence[q.q] == 3)
      ++valence_crossings;
    collect_affected_edges(m, q.t, q.n, affected);
    if (!std::binary_search(affected.begin(), affected.end(), e)) missed.add("the swapped edge itself");
    std::map<Index, bool> quad_changed;  // ORed over the calls: an edge may come more than once
    for_each_affected_edge(m, q.t, q.n, [&](Index x, bool changed) { quad_changed[x] |= changed; });
    const std::vector<SwapEval> after = evaluate_all();
    // An edge said to keep its quad keeps its four corners, and so its rejection by a corner-only rule.
    for (const auto& [x, changed] : quad_changed) {
      if (changed) continue;
      const Quad now = quad_of(m, x);
      const Quad& was = before[x].quad;
      const std::array<Index, 4> a{now.r, now.p, now.q, now.s}, b{was.r, was.p, was.q, was.s};
      if (!m.locked[x] && !std::is_permutation(a.begin(), a.end(), b.begin()))
        missed.add("edge " + std::to_string(x) + " said to keep its quad changed corners");
      const Rejection r = before[x].rejection;
      if (r != Rejection::Upward && r != Rejection::Degenerate && r != Rejection::Thin && r != Rejection::Locked)
        continue;
      ++kept_rejections;
      if (after[x].allowed()) missed.add("edge " + std::to_string(x) + " said to keep its quad became allowed");
    }
    for (Index x = 0; x < ne; ++x) {
      if (std::binary_search(affected.begin(), affected.end(), x)) continue;
      if (after[x].rejection != before[x].rejection || !(after[x].delta == before[x].delta)) {
        std::ostringstream os;
        os.precision(17);
        os << "swap " << done << " of edge " << e << " changed edge " << x << " (not listed): rejection "
           << to_string(before[x].rejection) << " -> " << to_string(after[x].rejection) << ", delta "
           << before[x].delta << " -> " << after[x].delta;
        missed.add(os.str());
      }
    }
    before = after;
  }
  EXPECT_EQ(done, swaps);
  EXPECT_GT(valence_crossings, 0) << "the valence limit was never crossed: the test missed that case";
  EXPECT_GT(kept_rejections, 0) << "no corner-only rejection next to a swap: the quad_changed flag went untested";
  EXPECT_EQ(missed.count, 0) << missed.first.str();
}

TEST(SwapAffected, ListIsCompleteOnTerrain) {
  const Tin tin = test::random_terrain(150, 41);
  for (const EnergyParams& ep : kEnergies) {
    SCOPED_TRACE(describe(ep));
    check_affected_edges(tin, ep, {}, 250, 42);
  }
}

TEST(SwapAffected, ListIsCompleteOnClosedMeshes) {
  const Tin tin = test::noisy_sphere(4, 0.05, 43);
  for (const EnergyParams& ep : {kEnergies[0], kEnergies[4]}) {
    SCOPED_TRACE(describe(ep));
    check_affected_edges(tin, ep, general_rules(), 250, 44);
  }
}

// ---- the rules, on hand-built quads: t = (r, p, q) = (0, 1, 2), n = (s, q, p) = (3, 2, 1), edge id 0 ----

Tin quad(Vec3 r, Vec3 p, Vec3 q, Vec3 s) { return test::make_tin({r, p, q, s}, {{0, 1, 2}, {3, 2, 1}}); }

// Unit square r = (0,1), p = (0,0), q = (1,1), s = (1,0) with heights.
Tin square(double zr, double zp, double zq, double zs) {
  return quad({0, 1, zr}, {0, 0, zp}, {1, 1, zq}, {1, 0, zs});
}

OptMesh mesh_with_valence(Tin& tin, const SwapRules& rules, const EnergyParams& ep = {}) {
  OptMesh m = make_opt_mesh(tin, ep, rules);
  std::fill(m.valence.begin(), m.valence.end(), 10);
  return m;
}

// Evaluates edge e and checks that the counters file it under the same rejection.
Rejection rejection_of(const OptMesh& m, Index e) {
  const SwapEval ev = evaluate_swap(m, e);
  SwapCounters c;
  c.count(ev);
  EXPECT_EQ(c.rejected[static_cast<int>(ev.rejection)], 1u);
  EXPECT_EQ(c.attempts, 1u);
  return ev.rejection;
}

TEST(SwapRule, ValenceThreeEndpointIsRejected) {
  Tin tin = square(0, 0.1, 0.2, 0.3);
  OptMesh m = make_opt_mesh(tin, {}, {});
  ASSERT_EQ(m.edges(), 1u);
  // A lone quad: p and q have valence 3 (r, q, s), r and s valence 2.
  EXPECT_EQ(m.valence, (std::vector<Index>{2, 3, 3, 2}));
  EXPECT_EQ(rejection_of(m, 0), Rejection::Valence);
  m.valence[1] = 4;
  EXPECT_EQ(rejection_of(m, 0), Rejection::Valence);  // q still at 3
  m.valence[2] = 4;
  EXPECT_EQ(rejection_of(m, 0), Rejection::None);  // r, s at 2 do not matter: they gain an edge
  m.valence[1] = 3;
  EXPECT_EQ(rejection_of(m, 0), Rejection::Valence);
}

TEST(SwapRule, NonConvexQuadIsRejectedAsUpward) {
  Tin tin = quad({1, 1, 0}, {0, 0, 0}, {2, 0, 0.1}, {2.5, -0.2, 0});
  OptMesh m = mesh_with_valence(tin, {});
  EXPECT_EQ(rejection_of(m, 0), Rejection::Upward);
  // r, p, s collinear in XY: the new triangle would have no area in plan, which terrain rules forbid.
  Tin flat = quad({-1, 0, 1}, {0, 0, 0}, {0, 1, 0}, {1, 0, 2});
  OptMesh mf = mesh_with_valence(flat, {});
  EXPECT_EQ(rejection_of(mf, 0), Rejection::Upward);
  // A general mesh has no up direction: there the fold shows as a dihedral near 180 degrees instead.
  SwapRules general = general_rules();
  OptMesh mg = mesh_with_valence(tin, general);
  EXPECT_EQ(rejection_of(mg, 0), Rejection::Dihedral);
  general.max_dihedral = pi;
  OptMesh mg180 = mesh_with_valence(tin, general);
  EXPECT_EQ(rejection_of(mg180, 0), Rejection::None);
}

TEST(SwapRule, SharpNewDiagonalIsRejectedAsDihedral) {
  // p, q 10 above r, s: the new diagonal r-s lies in a valley with faces at ~86 degrees (dihedral ~172).
  Tin tin = square(0, 10, 10, 0);
  OptMesh m = mesh_with_valence(tin, {});
  EXPECT_EQ(rejection_of(m, 0), Rejection::Dihedral);
  SwapRules lax;
  lax.max_dihedral = 179 * pi / 180;
  OptMesh ml = mesh_with_valence(tin, lax);
  EXPECT_EQ(rejection_of(ml, 0), Rejection::None);
  // A gentle version of the same quad passes the default tau.
  Tin gentle = square(0, 0.5, 0.5, 0);
  OptMesh mg = mesh_with_valence(gentle, {});
  EXPECT_EQ(rejection_of(mg, 0), Rejection::None);
}

TEST(SwapRule, SharpOuterEdgeIsRejectedAsDihedral) {
  // Flat r, p, q; s = 5 up. Outer triangle (p, r, w) rises 5 to the west: after the swap r-p lies in a
  // V between z = 5x (new t) and z = -5x (outer), about 158 degrees; the new diagonal itself is ~88.
  Tin tin = test::make_tin({{0, 1, 0}, {0, 0, 0}, {1, 1, 0}, {1, 0, 5}, {-1, 0.5, 5}},
                           {{0, 1, 2}, {3, 2, 1}, {1, 0, 4}});
  OptMesh m = mesh_with_valence(tin, {});
  const Index e = find_edge(m, 1, 2);
  ASSERT_NE(e, kNone);
  const Vec3 new_t = test::ref_normal(test::make_tin(tin.vertices, {{0, 1, 3}}), 0);
  const Vec3 new_n = test::ref_normal(test::make_tin(tin.vertices, {{3, 2, 0}}), 0);
  const Vec3 outer = test::ref_normal(tin, 2);
  ASSERT_LT(test::ref_angle(new_t, new_n), 2 * pi / 3);
  ASSERT_GT(test::ref_angle(new_t, outer), 2 * pi / 3);
  EXPECT_EQ(rejection_of(m, e), Rejection::Dihedral);
  SwapRules lax;
  lax.max_dihedral = 179 * pi / 180;
  OptMesh ml = mesh_with_valence(tin, lax);
  EXPECT_EQ(rejection_of(ml, e), Rejection::None);
}

// Regular tetrahedron, faces oriented outward.
Tin tetrahedron() {
  std::vector<Vec3> v = {{1, 1, 1}, {1, -1, -1}, {-1, 1, -1}, {-1, -1, 1}};
  std::vector<Triangle> t = {{0, 1, 2}, {0, 1, 3}, {0, 2, 3}, {1, 2, 3}};
  for (Triangle& f : t) {
    const Vec3 a = v[f[0]], b = v[f[1]], c = v[f[2]];
    if (dot(cross(b - a, c - a), a + b + c) < 0) std::swap(f[1], f[2]);
  }
  return test::make_tin(v, t);
}

TEST(SwapRule, ExistingEdgeIsRejectedOnATetrahedron) {
  Tin tin = tetrahedron();
  ASSERT_TRUE(validate(tin, kClosed).ok);
  OptMesh m = make_opt_mesh(tin, {}, general_rules());
  ASSERT_EQ(m.edges(), 6u);
  for (Index e = 0; e < 6; ++e) EXPECT_EQ(rejection_of(m, e), Rejection::Valence);  // all valences 3
  std::fill(m.valence.begin(), m.valence.end(), 10);
  for (Index e = 0; e < 6; ++e) EXPECT_EQ(rejection_of(m, e), Rejection::ExistingEdge);  // r-s is an edge
}

TEST(SwapRule, DegenerateNewTriangleIsRejected) {
  // r, p, s collinear in 3D: the new triangle (r, p, s) has no normal.
  Tin tin = quad({-1, 0, 0}, {0, 0, 0}, {0, 1, 0}, {1, 0, 0});
  OptMesh m = mesh_with_valence(tin, general_rules());
  EXPECT_EQ(rejection_of(m, 0), Rejection::Degenerate);
  // Nearly collinear (smallest angle ~1e-6 rad, under kSliver): convex in plan, so it passes the terrain
  // rule, but the sliver would still be created.
  Tin sliver = quad({-1, 0, 0}, {0, 0, 0}, {0, 1, 0}, {1, 1e-6, 0});
  OptMesh ms = mesh_with_valence(sliver, {});
  EXPECT_EQ(rejection_of(ms, 0), Rejection::Degenerate);
  OptMesh msg = mesh_with_valence(sliver, general_rules());
  EXPECT_EQ(rejection_of(msg, 0), Rejection::Degenerate);
}

TEST(SwapRule, ThinNewTriangleIsRejected) {
  // New triangle (r, p, s) = (-1, 0), (0, 0), (1, h): height over its longest edge about h / 4.
  auto thin_quad = [](double h) { return quad({-1, 0, 0}, {0, 0, 0}, {0, 1, 0}, {1, h, 0}); };
  Tin thin = thin_quad(0.05);  // thickness 0.0125: a real triangle, but under the default 0.02
  OptMesh m = mesh_with_valence(thin, {});
  EXPECT_EQ(rejection_of(m, 0), Rejection::Thin);
  OptMesh mg = mesh_with_valence(thin, general_rules());
  EXPECT_EQ(rejection_of(mg, 0), Rejection::Thin);
  SwapRules paper;
  paper.min_thickness = 0;  // the paper's rules only
  OptMesh mp = mesh_with_valence(thin, paper);
  EXPECT_EQ(rejection_of(mp, 0), Rejection::None);
  Tin thick = thin_quad(0.1);  // thickness 0.0249
  OptMesh mt = mesh_with_valence(thick, {});
  EXPECT_EQ(rejection_of(mt, 0), Rejection::None);
  // Only creating a thin triangle is refused: the swap back, which removes it, is allowed.
  Tin back = test::make_tin(thin.vertices, {{0, 1, 3}, {3, 2, 0}});
  OptMesh mb = mesh_with_valence(back, {});
  EXPECT_EQ(rejection_of(mb, 0), Rejection::None);
}

TEST(SwapRule, LockedEdgeIsRejected) {
  Tin tin = square(0, 0.5, 0.5, 0);
  OptMesh m = mesh_with_valence(tin, {});
  ASSERT_EQ(rejection_of(m, 0), Rejection::None);
  m.locked[0] = 1;
  EXPECT_EQ(rejection_of(m, 0), Rejection::Locked);
  m.valence[1] = 3;  // locked is reported whatever else is wrong
  EXPECT_EQ(rejection_of(m, 0), Rejection::Locked);
}

TEST(SwapRule, AllowedSwapGivesValidTinWithDiagonalRS) {
  Tin tin = square(0, 0.5, 0.5, 0);
  OptMesh m = mesh_with_valence(tin, {});
  const SwapEval ev = evaluate_swap(m, 0);
  ASSERT_TRUE(ev.allowed());
  apply_swap(m, 0, ev);
  const Validation v = validate(tin);
  EXPECT_TRUE(v.ok) << first_problem(v);
  const std::set<test::EdgeKey> edges = test::all_edges(tin);
  EXPECT_TRUE(edges.count({0, 3}));   // r-s
  EXPECT_FALSE(edges.count({1, 2}));  // p-q is gone
  const Quad q = quad_of(m, 0);
  EXPECT_EQ(test::edge_key(q.p, q.q), test::edge_key(0, 3));
  EXPECT_EQ(m.valence, (std::vector<Index>{11, 9, 9, 11}));
  // Ridge p-q became valley r-s of the same length and dihedral: F^c is unchanged by symmetry.
  EXPECT_NEAR(ev.delta, 0.0, 1e-15);
}

TEST(SwapRule, AllowedSwapOnDelaunayTinKeepsItValid) {
  Tin tin = test::random_terrain(200, 51);
  OptMesh m = make_opt_mesh(tin, {}, {});
  int swapped = 0;
  for (Index e = 0; e < static_cast<Index>(m.edges()) && swapped < 20; e += 7) {
    const SwapEval ev = evaluate_swap(m, e);
    if (!ev.allowed()) continue;
    const Quad before = quad_of(m, e);
    const std::set<test::EdgeKey> old_edges = test::all_edges(tin);
    apply_swap(m, e, ev);
    ++swapped;
    const std::set<test::EdgeKey> new_edges = test::all_edges(tin);
    EXPECT_TRUE(new_edges.count(test::edge_key(before.r, before.s)));
    EXPECT_FALSE(new_edges.count(test::edge_key(before.p, before.q)));
    EXPECT_EQ(new_edges.size(), old_edges.size());
    const Validation v = validate(tin);
    ASSERT_TRUE(v.ok) << first_problem(v);
  }
  EXPECT_EQ(swapped, 20);
}

TEST(SwapProperty, DeltaMatchesGlobalWhenASliverIsSwappedAway) {
  // Sliver (p, r, w), w 1e-6 beside the middle of r-p (2 area / l^2 = 2e-6 < kSliver), in a valid TIN.
  // Swapping r-p removes it. energy.h: a degenerate triangle adds no energy, and the optimiser's delta
  // counts its edges as 0; the global functional must measure the swap the same way.
  const Tin tin = test::make_tin({{0, 1, 0}, {0, 0, 0.3}, {1, 1, 0.2}, {1, 0, 0.6}, {-1e-6, 0.5, 0.15}},
                                 {{0, 1, 2}, {3, 2, 1}, {1, 0, 4}});
  ASSERT_TRUE(validate(tin).ok);
  ASSERT_TRUE(test::is_zero_vec(triangle_normal(tin, 1, 0, 4)));
  for (const EnergyParams& ep : kEnergies) {
    SCOPED_TRACE(describe(ep));
    Tin work = tin;
    OptMesh m = mesh_with_valence(work, {}, ep);
    const Index e = find_edge(m, 0, 1);
    const SwapEval ev = evaluate_swap(m, e);
    ASSERT_TRUE(ev.allowed()) << to_string(ev.rejection);
    const double f0 = total_energy(work, ep);
    apply_swap(m, e, ev);
    EXPECT_TRUE(validate(work).ok);
    EXPECT_NEAR(ev.delta, total_energy(work, ep) - f0, 1e-9 * std::max(f0, 1e-12));
  }
}

}  // namespace
}  // namespace tinopt
