#include "optimize/swap.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "core/predicates.h"
#include "core/fork_join.h"

namespace tinopt {
namespace {

// Signed l*b/4 of an edge (u, ...) between a face with normal a and a face whose far corner is w.
double quarter_lb(const Tin& tin, double length, const Vec3& a, const Vec3& b, Index u, Index w) {
  return length * signed_dihedral(tin, a, b, u, w) / 4;
}

// The corner of triangle x that is not on its edge shared with triangle y.
Index far_corner(const Tin& tin, Index x, Index y) {
  return tin.triangles[x][neighbour_slot(tin.neighbours[x], y)];
}

// True when r and s are already joined: some triangle around r also has s as a corner.
bool joined(const Tin& tin, Index start, Index r, Index s) {
  for (int dir = 0; dir < 2; ++dir) {
    Index x = start;
    for (int guard = 0; guard < 1 << 16; ++guard) {
      if (vertex_slot(tin.triangles[x], s) != kNone) return true;
      const Index k = vertex_slot(tin.triangles[x], r);
      const Index y = tin.neighbours[x][dir == 0 ? prev3(k) : next3(k)];
      if (y == kNone) break;
      if (y == start) return false;  // closed fan: all seen
      x = y;
    }
  }
  return false;
}

}  // namespace

OptMesh make_opt_mesh(Tin& tin, const EnergyParams& energy, const SwapRules& rules) {
  OptMesh m;
  m.tin = &tin;
  m.energy = energy;
  m.rules = rules;
  const std::size_t nt = tin.triangles.size();
  m.normals = triangle_normals(tin);
  m.edge_of.assign(3 * nt, kNone);
  m.valence.assign(tin.vertices.size(), 0);
  m.edge_half.reserve(3 * nt / 2 + 1);
  for (std::size_t t = 0; t < nt; ++t)
    for (Index i = 0; i < 3; ++i) {
      const Index n = tin.neighbours[t][i];
      if (n != kNone && n < static_cast<Index>(t)) continue;  // counted from the other side
      ++m.valence[tin.triangles[t][next3(i)]];
      ++m.valence[tin.triangles[t][prev3(i)]];
      if (n == kNone) continue;
      const Index e = static_cast<Index>(m.edge_half.size());
      m.edge_half.push_back(static_cast<Index>(3 * t + i));
      m.edge_of[3 * t + i] = e;
      m.edge_of[3 * n + neighbour_slot(tin.neighbours[n], static_cast<Index>(t))] = e;
    }
  m.locked.assign(m.edges(), 0);
  m.gap2_max = 2.0 * (1.0 - std::cos(rules.max_dihedral));
  // Lengths and (c, alpha) energies: every entry on its own, so large TINs fill two halves at once.
  const std::size_t ne = m.edges();
  const bool curvature = energy.kind == EnergyKind::Curvature;
  if (!curvature) m.edge_energy.resize(ne);
  for_halves(ne, [&](std::size_t lo, std::size_t hi) {
    for (std::size_t e = lo; e < hi; ++e) {
      const Index h = m.edge_half[e], t = h / 3, n = tin.neighbours[t][h % 3];
      const Triangle& a = tin.triangles[t];
      if (!curvature)
        m.edge_energy[e] = edge_energy(energy.kind, energy.gamma, edge_length(tin, a[next3(h % 3)], a[prev3(h % 3)]),
                                       m.normals[t], m.normals[n]);
    }
  });
  if (curvature) {
    m.vertex_h.assign(tin.vertices.size(), 0.0);
    for (std::size_t e = 0; e < m.edges(); ++e) {
      const Quad q = quad_of(m, static_cast<Index>(e));
      const double lb = quarter_lb(tin, edge_length(tin, q.p, q.q), m.normals[q.t], m.normals[q.n], q.p, q.s);
      m.vertex_h[q.p] += lb;
      m.vertex_h[q.q] += lb;
    }
  }
  return m;
}

Quad quad_of(const OptMesh& m, Index e) {
  const Tin& tin = *m.tin;
  const Index h = m.edge_half[e];
  Quad q;
  q.t = h / 3;
  q.i = h % 3;
  q.n = tin.neighbours[q.t][q.i];
  q.j = neighbour_slot(tin.neighbours[q.n], q.t);
  const Triangle& a = tin.triangles[q.t];
  const Triangle& b = tin.triangles[q.n];
  q.r = a[q.i];
  q.p = a[next3(q.i)];
  q.q = a[prev3(q.i)];
  q.s = b[q.j];
  q.t_rp = tin.neighbours[q.t][prev3(q.i)];
  q.t_qr = tin.neighbours[q.t][next3(q.i)];
  q.t_sq = tin.neighbours[q.n][prev3(q.j)];
  q.t_ps = tin.neighbours[q.n][next3(q.j)];
  return q;
}

namespace {

// Rules valence and upward (terrain) or existing_edge (general mesh): what the quad's corners allow.
Rejection corner_rules(const OptMesh& m, const Quad& q) {
  if (m.valence[q.p] <= 3 || m.valence[q.q] <= 3) return Rejection::Valence;
  const Tin& tin = *m.tin;
  if (m.rules.terrain) {
    const Vec3 &vr = tin.vertices[q.r], &vp = tin.vertices[q.p], &vq = tin.vertices[q.q], &vs = tin.vertices[q.s];
    // Both new triangles counter-clockwise in XY <=> the quad is strictly convex; then r-s cannot exist yet.
    if (orient2d(vr, vp, vs) <= 0 || orient2d(vs, vq, vr) <= 0) return Rejection::Upward;
  } else if (joined(tin, q.t, q.r, q.s)) {
    return Rejection::ExistingEdge;
  }
  return Rejection::None;
}

// Rules degenerate and thin on the new triangles t = (r, p, s) and n = (s, q, r), whose normals it leaves
// in ev.nt and ev.nn.
Rejection new_triangle_rules(const OptMesh& m, SwapEval& ev) {
  const Quad& q = ev.quad;
  double thick_t = 0, thick_n = 0;
  ev.nt = triangle_normal(*m.tin, q.r, q.p, q.s, thick_t);
  ev.nn = triangle_normal(*m.tin, q.s, q.q, q.r, thick_n);
  if (is_zero(ev.nt) || is_zero(ev.nn)) return Rejection::Degenerate;
  if (std::min(thick_t, thick_n) < m.rules.min_thickness) return Rejection::Thin;
  return Rejection::None;
}

// The four outer edges of the quad in a fixed order: r-p, q-r (now on n), s-q, p-s (now on t). For each,
// the triangle across it (kNone on the boundary), its ends, and the normal on the quad's side before
// and after the swap.
struct OuterEdges {
  Index tri[4];
  Index u[4], v[4];
  const Vec3* before[4];
  const Vec3* after[4];
};

OuterEdges outer_edges(const OptMesh& m, const SwapEval& ev) {
  const Quad& q = ev.quad;
  return {{q.t_rp, q.t_qr, q.t_sq, q.t_ps},
          {q.r, q.q, q.s, q.p},
          {q.p, q.r, q.q, q.s},
          {&m.normals[q.t], &m.normals[q.t], &m.normals[q.n], &m.normals[q.n]},
          {&ev.nt, &ev.nn, &ev.nn, &ev.nt}};
}

// Rule dihedral: the new diagonal or an outer edge would bend by more than the ceiling.
Rejection dihedral_rule(const OptMesh& m, const SwapEval& ev, const OuterEdges& outer) {
  auto too_sharp = [&](const Vec3& a, const Vec3& b) {
    const Vec3 d = a - b;
    return dot(d, d) > m.gap2_max;
  };
  if (too_sharp(ev.nt, ev.nn)) return Rejection::Dihedral;
  for (int k = 0; k < 4; ++k) {
    const Index o = outer.tri[k];
    if (o != kNone && !is_zero(m.normals[o]) && too_sharp(*outer.after[k], m.normals[o])) return Rejection::Dihedral;
  }
  return Rejection::None;
}

// Ids and lengths of the outer edges (boundary ones are never needed: they carry no energy). The lengths
// come from the quad's corners, already loaded, rather than from a per-edge array: 24 bytes a point less,
// and no cache miss.
struct OuterIds {
  Index id[4];
  double len[4];
};

OuterIds outer_ids(const OptMesh& m, const Quad& q) {
  OuterIds out{{m.edge_of[3 * q.t + prev3(q.i)], m.edge_of[3 * q.t + next3(q.i)], m.edge_of[3 * q.n + prev3(q.j)],
                m.edge_of[3 * q.n + next3(q.j)]},
               {}};
  const Index u[4] = {q.r, q.q, q.s, q.p}, v[4] = {q.p, q.r, q.q, q.s};
  for (int k = 0; k < 4; ++k) out.len[k] = out.id[k] == kNone ? 0 : edge_length(*m.tin, u[k], v[k]);
  return out;
}

// Curvature: each changed edge moves l*b/4 at both its ends; only r, p, q, s are touched. Fills ev.dh,
// ev.delta and ev.scale.
void curvature_delta(const OptMesh& m, const OuterEdges& outer, SwapEval& ev) {
  const Tin& tin = *m.tin;
  const Quad& q = ev.quad;
  const OuterIds ids = outer_ids(m, q);
  const double new_rs = quarter_lb(tin, ev.new_length, ev.nt, ev.nn, q.r, q.q);
  const double old_pq = quarter_lb(tin, edge_length(tin, q.p, q.q), m.normals[q.t], m.normals[q.n], q.p, q.s);
  double dh[4] = {new_rs, -old_pq, -old_pq, new_rs};  // r, p, q, s
  const int slot_u[4] = {0, 2, 3, 1}, slot_v[4] = {1, 0, 2, 3};  // r-p, q-r, s-q, p-s as indices into dh
  for (int k = 0; k < 4; ++k) {
    const Index o = outer.tri[k];
    if (o == kNone) continue;
    const Index w = far_corner(tin, o, k < 2 ? q.t : q.n);
    const double len = ids.len[k];
    const double d = quarter_lb(tin, len, *outer.after[k], m.normals[o], outer.u[k], w) -
                     quarter_lb(tin, len, *outer.before[k], m.normals[o], outer.u[k], w);
    dh[slot_u[k]] += d;
    dh[slot_v[k]] += d;
  }
  const Index vid[4] = {q.r, q.p, q.q, q.s};
  for (int k = 0; k < 4; ++k) {
    const double h0 = m.vertex_h[vid[k]], h1 = h0 + dh[k];
    ev.dh[k] = dh[k];
    ev.delta += std::fabs(h1) - std::fabs(h0);
    ev.scale += std::fabs(h1) + std::fabs(h0);
  }
}

// c / alpha: the diagonal's change, then the four outer edges' changes summed in an order fixed by
// their vertex ids, so the reverse swap sums the same numbers negated: delta(undo) == -delta exactly.
// Fills ev.new_energy, ev.delta and ev.scale.
void edge_energy_delta(const OptMesh& m, Index e, const OuterEdges& outer, SwapEval& ev) {
  const OuterIds ids = outer_ids(m, ev.quad);
  ev.new_energy[0] = edge_energy(m.energy.kind, m.energy.gamma, ev.new_length, ev.nt, ev.nn);
  const double diag_before = m.edge_energy[e];
  std::pair<std::uint64_t, double> terms[4];
  ev.scale = ev.new_energy[0] + diag_before;
  for (int k = 0; k < 4; ++k) {
    const Index o = outer.tri[k];
    double before = 0, after = 0;
    if (o != kNone) {
      before = m.edge_energy[ids.id[k]];
      after = edge_energy(m.energy.kind, m.energy.gamma, ids.len[k], *outer.after[k], m.normals[o]);
    }
    ev.new_energy[k + 1] = after;
    ev.scale += before + after;
    const auto a = static_cast<std::uint32_t>(std::min(outer.u[k], outer.v[k]));
    const auto b = static_cast<std::uint32_t>(std::max(outer.u[k], outer.v[k]));
    terms[k] = {(std::uint64_t{a} << 32) | b, after - before};
  }
  std::sort(std::begin(terms), std::end(terms),
            [](const auto& x, const auto& y) { return x.first < y.first; });
  ev.delta = (ev.new_energy[0] - diag_before) + terms[0].second + terms[1].second + terms[2].second + terms[3].second;
}

}  // namespace

// The rules in the order of docs/optimizer.md (each rejection counted under the first rule that fails),
// then the energy change of the five edges that change.
void evaluate_swap(const OptMesh& m, Index e, SwapEval& ev) {
  // Every other field is written before it is read, on each path that reads it.
  ev.delta = ev.scale = 0;
  if (m.locked[e]) {
    ev.rejection = Rejection::Locked;
    return;
  }
  ev.quad = quad_of(m, e);
  if ((ev.rejection = corner_rules(m, ev.quad)) != Rejection::None) return;
  if ((ev.rejection = new_triangle_rules(m, ev)) != Rejection::None) return;
  const OuterEdges outer = outer_edges(m, ev);
  if ((ev.rejection = dihedral_rule(m, ev, outer)) != Rejection::None) return;
  ev.new_length = edge_length(*m.tin, ev.quad.r, ev.quad.s);
  if (m.energy.kind == EnergyKind::Curvature) curvature_delta(m, outer, ev);
  else edge_energy_delta(m, e, outer, ev);
}

SwapEval evaluate_swap(const OptMesh& m, Index e) {
  SwapEval ev;
  evaluate_swap(m, e, ev);
  return ev;
}

void apply_swap(OptMesh& m, Index e, const SwapEval& ev) {
  Tin& tin = *m.tin;
  const Quad& q = ev.quad;
  const Index e_rp = m.edge_of[3 * q.t + prev3(q.i)], e_qr = m.edge_of[3 * q.t + next3(q.i)];
  const Index e_sq = m.edge_of[3 * q.n + prev3(q.j)], e_ps = m.edge_of[3 * q.n + next3(q.j)];

  tin.triangles[q.t] = {q.r, q.p, q.s};
  tin.triangles[q.n] = {q.s, q.q, q.r};
  tin.neighbours[q.t] = {q.t_ps, q.n, q.t_rp};
  tin.neighbours[q.n] = {q.t_qr, q.t, q.t_sq};
  // p-s moved from n to t, q-r from t to n: their outer triangles must point at the new owner.
  if (q.t_ps != kNone) tin.neighbours[q.t_ps][neighbour_slot(tin.neighbours[q.t_ps], q.n)] = q.t;
  if (q.t_qr != kNone) tin.neighbours[q.t_qr][neighbour_slot(tin.neighbours[q.t_qr], q.t)] = q.n;

  const Index new_edges[6] = {e_ps, e, e_rp, e_qr, e, e_sq};
  for (int k = 0; k < 6; ++k) {
    const Index h = 3 * (k < 3 ? q.t : q.n) + k % 3;
    m.edge_of[h] = new_edges[k];
    if (new_edges[k] != kNone) m.edge_half[new_edges[k]] = h;
  }
  --m.valence[q.p];
  --m.valence[q.q];
  ++m.valence[q.r];
  ++m.valence[q.s];
  m.normals[q.t] = ev.nt;
  m.normals[q.n] = ev.nn;
  if (m.energy.kind == EnergyKind::Curvature) {
    const Index vid[4] = {q.r, q.p, q.q, q.s};
    for (int k = 0; k < 4; ++k) m.vertex_h[vid[k]] += ev.dh[k];
  } else {
    const Index ids[5] = {e, e_rp, e_qr, e_sq, e_ps};
    for (int k = 0; k < 5; ++k)
      if (ids[k] != kNone) m.edge_energy[ids[k]] = ev.new_energy[k];
  }
}

void collect_affected_edges(const OptMesh& m, Index t, Index n, std::vector<Index>& out) {
  out.clear();
  for_each_affected_edge(m, t, n, [&](Index e, bool) { out.push_back(e); });
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
}

double cached_energy(const OptMesh& m) {
  double f = 0;
  if (m.energy.kind == EnergyKind::Curvature)
    for (double h : m.vertex_h) f += std::fabs(h);
  else
    for (double x : m.edge_energy) f += x;
  return f;
}

double cache_discrepancy(const OptMesh& m) {
  OptMesh fresh = make_opt_mesh(*m.tin, m.energy, m.rules);
  double worst = 0;
  auto rel = [](double a, double b) { return std::fabs(a - b) / std::max({1e-300, std::fabs(a), std::fabs(b)}); };
  if (fresh.valence != m.valence) worst = 1;
  for (std::size_t t = 0; t < m.normals.size(); ++t)
    if (!(fresh.normals[t] == m.normals[t])) worst = 1;
  for (std::size_t e = 0; e < m.edge_energy.size(); ++e) {
    const Quad q = quad_of(m, static_cast<Index>(e));
    const double f = edge_energy(m.energy.kind, m.energy.gamma, edge_length(*m.tin, q.p, q.q), fresh.normals[q.t], fresh.normals[q.n]);
    worst = std::max(worst, rel(f, m.edge_energy[e]));
  }
  for (std::size_t v = 0; v < m.vertex_h.size(); ++v)
    worst = std::max(worst, std::fabs(fresh.vertex_h[v] - m.vertex_h[v]) / (1 + std::fabs(fresh.vertex_h[v])));
  return worst;
}

}  // namespace tinopt
