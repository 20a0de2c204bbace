// The edge-swap engine shared by every strategy: the mesh state an optimiser edits, the local energy
// change of one swap (only the five edges of its quad change), and the swap rules of section 3.3.
//
// An interior edge e joins triangles t = (r, p, q) and n = (s, q, p) (both counter-clockwise); swapping it
// replaces diagonal p-q by r-s, giving t = (r, p, s) and n = (s, q, r). Edge ids are stable across swaps.
#pragma once
#include <array>
#include <cstdint>
#include <vector>

#include "core/energy.h"
#include "core/tin.h"

namespace tinopt {

struct SwapRules {
  double max_dihedral = 2.0943951023931953;  // tau in radians (120 degrees)
  bool terrain = true;                       // new triangles must face up (strictly convex quad in XY)
  // No new triangle thinner than this: height over its longest edge (3D), i.e. 2 area / longest^2.
  // 0.02 is a smallest angle of 1.1-2.3 degrees; see "Thin triangles" in docs/optimizer.md.
  double min_thickness = 0.02;
};

// Why a swap was refused. One list makes both the enum and its names, so the counters sized by
// kRejectionKinds cannot miss a kind.
#define TINOPT_REJECTIONS(X)                                                                       \
  X(None, "none") X(Locked, "locked") X(Valence, "valence") X(Upward, "upward")                  \
  X(ExistingEdge, "existing_edge") X(Degenerate, "degenerate") X(Thin, "thin") X(Dihedral, "dihedral")
#define TINOPT_REJECTION_ENUMERATOR(value, name) value,
#define TINOPT_REJECTION_ROW(value, name) {Rejection::value, name},
enum class Rejection : std::uint8_t { TINOPT_REJECTIONS(TINOPT_REJECTION_ENUMERATOR) };
inline constexpr auto kRejections = name_table<EnumName<Rejection>>("rejection", {TINOPT_REJECTIONS(TINOPT_REJECTION_ROW)});
#undef TINOPT_REJECTION_ROW
#undef TINOPT_REJECTION_ENUMERATOR
#undef TINOPT_REJECTIONS
static_assert(kRejections.indexed());
constexpr const auto& names_of(Rejection) { return kRejections; }
inline constexpr int kRejectionKinds = static_cast<int>(kRejections.size());

struct OptMesh {
  Tin* tin = nullptr;
  EnergyParams energy;
  std::vector<Vec3> normals;        // per triangle, unit; zero for a degenerate input triangle
  std::vector<Index> edge_of;       // per half-edge 3t+i: interior edge id, or kNone on the boundary
  std::vector<Index> edge_half;     // per edge: one of its two half-edges
  std::vector<double> edge_energy;  // per edge: its current E_e (c and alpha energies)
  std::vector<Index> valence;       // per vertex: number of incident edges
  std::vector<std::uint8_t> locked; // per edge: never swapped (breaklines)
  std::vector<double> vertex_h;     // curvature energy only: 1/4 sum l_e b_e per vertex
  double gap2_max = 0;              // |n0 - n1|^2 at the dihedral ceiling tau
  SwapRules rules;

  std::size_t edges() const { return edge_half.size(); }
};

// Builds the optimiser's view of `tin` (which it then edits in place; keep it alive).
OptMesh make_opt_mesh(Tin& tin, const EnergyParams& energy, const SwapRules& rules);

// The quad around edge e.
struct Quad {
  Index t, i, n, j;  // the two triangles and the slot of the edge in each
  Index r, p, q, s;  // t = (r, p, q), n = (s, q, p)
  Index t_rp, t_qr, t_sq, t_ps;  // outer neighbours across r-p, q-r, s-q, p-s (kNone on the boundary)
};
Quad quad_of(const OptMesh& m, Index e);

struct SwapEval {
  Rejection rejection = Rejection::None;
  double delta = 0;  // F(after) - F(before), valid when allowed
  double scale = 0;  // sum of |terms| that made delta: the size of its rounding error
  std::array<double, 4> dh{};          // curvature: change of vertex_h at r, p, q, s
  std::array<double, 5> new_energy{};  // c/alpha: new E of the diagonal and of the outer edges r-p, q-r, s-q, p-s
  Vec3 nt{}, nn{};                     // normals of the new triangles
  double new_length = 0;               // 3D length of the new diagonal r-s
  Quad quad{};                         // the quad it was evaluated on
  bool allowed() const { return rejection == Rejection::None; }
};

// Whether a refusal read only the quad's four corners (and the lock): it answers the same while the quad
// stands, however the triangles around it change.
constexpr bool reads_only_the_quad(Rejection r) {
  return r == Rejection::Locked || r == Rejection::Upward || r == Rejection::Degenerate || r == Rejection::Thin;
}

// The energy change of swapping e and whether the rules allow it. delta of a swap is exactly the
// negative of delta of the swap that undoes it (c and alpha energies).
SwapEval evaluate_swap(const OptMesh& m, Index e);
// The same into `ev`: a hot loop evaluates into its own SwapEval (200 bytes) instead of copying one there.
void evaluate_swap(const OptMesh& m, Index e, SwapEval& ev);

// Performs the swap evaluated as `eval` (which must be allowed and current). Afterwards the swapped
// edge's triangles are eval.quad.t = (r, p, s) and eval.quad.n = (s, q, r).
void apply_swap(OptMesh& m, Index e, const SwapEval& eval);

// The edges whose evaluation may have changed after a swap that produced triangles t and n: the edges
// of t, n and of the triangles around them; plus the edges at a corner whose valence crossed the rule's
// limit; plus, for the curvature energy and general meshes, every edge of every triangle at the quad's
// corners. Calls f(edge, quad_changed) for each; an edge may come more than once. quad_changed is false
// when the edge's own two triangles are as before (only energies, normals around it or valences moved):
// then the rules that read only the quad's four corners (upward, degenerate, thin) answer as before.
template <class F>
void for_each_affected_edge(const OptMesh& m, Index t, Index n, F&& f);

// The same edges as a sorted list without repeats (tests, diagnostics).
void collect_affected_edges(const OptMesh& m, Index t, Index n, std::vector<Index>& out);

// A change too small to be told from rounding: never made, and never counted as progress.
inline bool is_tie(const SwapEval& eval, double abs_floor) {
  return std::fabs(eval.delta) <= 1e-12 * eval.scale + abs_floor;
}

// Sum of the cached per-edge energies (c/alpha) or of |vertex_h| (curvature).
double cached_energy(const OptMesh& m);

// Checks the caches against a fresh computation; returns the largest relative discrepancy (tests).
double cache_discrepancy(const OptMesh& m);

// ---- implementation of the template above ----

// Calls f(x, k) for every triangle x around vertex v (k: v's slot in x), starting from triangle x0.
template <class F>
void for_each_in_fan(const Tin& tin, Index x0, Index v, F&& f) {
  Index x = x0;
  for (;;) {
    const Index k = vertex_slot(tin.triangles[x], v);
    f(x, k);
    const Index y = tin.neighbours[x][prev3(k)];
    if (y == x0) return;  // closed fan
    if (y == kNone) break;
    x = y;
  }
  for (x = x0;;) {  // open fan: the part on the other side of x0
    const Index y = tin.neighbours[x][next3(vertex_slot(tin.triangles[x], v))];
    if (y == kNone) return;
    x = y;
    f(x, vertex_slot(tin.triangles[x], v));
  }
}

template <class F>
void for_each_affected_edge(const OptMesh& m, Index t, Index n, F&& f) {
  const Tin& tin = *m.tin;
  // An edge of t or n is in a changed quad; any other edge here is in a quad of two unchanged triangles.
  auto edges_of = [&](Index x) {
    const bool changed = x == t || x == n;
    for (Index k = 0; k < 3; ++k)
      if (const Index e = m.edge_of[3 * x + k]; e != kNone)
        f(e, changed || tin.neighbours[x][k] == t || tin.neighbours[x][k] == n);
  };
  for (Index x : {t, n}) {
    edges_of(x);
    for (Index y : tin.neighbours[x])
      if (y != kNone && y != t && y != n) edges_of(y);
  }
  // After the swap t = (r, p, s), n = (s, q, r).
  const Index r = tin.triangles[t][0], p = tin.triangles[t][1], s = tin.triangles[t][2], q = tin.triangles[n][1];
  const bool everything = m.energy.kind == EnergyKind::Curvature || !m.rules.terrain;
  const Index corner[4] = {r, s, p, q}, start[4] = {t, t, t, n};
  for (int c = 0; c < 4; ++c) {
    // r, s gained an edge (4: swappable again); p, q lost one (3: no longer swappable).
    const bool crossed = m.valence[corner[c]] == (c < 2 ? 4 : 3);
    if (!everything && !crossed) continue;
    for_each_in_fan(tin, start[c], corner[c], [&](Index x, Index k) {
      if (everything) {
        edges_of(x);
      } else {
        for (Index slot : {next3(k), prev3(k)})  // the two edges of x at the corner
          if (const Index e = m.edge_of[3 * x + slot]; e != kNone)
            f(e, x == t || x == n || tin.neighbours[x][slot] == t || tin.neighbours[x][slot] == n);
      }
    });
  }
}

}  // namespace tinopt
