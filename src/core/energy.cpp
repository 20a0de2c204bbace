#include "core/energy.h"

#include <algorithm>
#include <vector>

#include "core/fork_join.h"

namespace tinopt {

Vec3 triangle_normal(const Tin& tin, Index a, Index b, Index c) {
  double thickness;
  return triangle_normal(tin, a, b, c, thickness);
}

Vec3 triangle_normal(const Tin& tin, Index a, Index b, Index c, double& thickness) {
  // Rotate (keeping orientation) so the smallest index leads: one bit pattern per oriented triangle.
  if (b < a && b < c) {
    const Index t = a;
    a = b, b = c, c = t;
  } else if (c < a && c < b) {
    const Index t = c;
    c = b, b = a, a = t;
  }
  const Vec3& pa = tin.vertices[a];
  const Vec3 u = tin.vertices[b] - pa, w = tin.vertices[c] - pa;
  const Vec3 n = cross(u, w);
  const double len = norm(n);
  // |n| = 2 * area. Below kSliver * (longest edge)^2 the direction is rounding noise, not geometry.
  const double longest2 = std::max({dot(u, u), dot(w, w), dot(u - w, u - w)});
  thickness = longest2 > 0 ? len / longest2 : 0;
  if (!(len > kSliver * longest2) || !std::isfinite(len)) return {0, 0, 0};
  return (1.0 / len) * n;
}

double signed_dihedral(const Tin& tin, const Vec3& np, const Vec3& nq, Index p, Index s) {
  if (is_zero(np) || is_zero(nq)) return 0;
  const double a = angle_from_gap2(normal_gap2(np, nq));
  if (a == 0) return 0;
  // Convex (a ridge) when the far corner of the other face lies below this face's plane.
  return dot(np, tin.vertices[s] - tin.vertices[p]) < 0 ? a : -a;
}

std::vector<Vec3> triangle_normals(const Tin& tin) {
  const std::size_t nt = tin.triangles.size();
  std::vector<Vec3> normals(nt);
  for_halves(nt, [&](std::size_t lo, std::size_t hi) {
    for (std::size_t t = lo; t < hi; ++t) {
      const Triangle& tri = tin.triangles[t];
      normals[t] = triangle_normal(tin, tri[0], tri[1], tri[2]);
    }
  });
  return normals;
}

double total_energy(const Tin& tin, const EnergyParams& params) {
  const std::vector<Vec3> normals = triangle_normals(tin);
  if (params.kind == EnergyKind::Curvature) {
    std::vector<double> h(tin.vertices.size(), 0.0);
    for_each_interior_edge(tin, [&](Index t, Index i, Index n) {
      const Index p = tin.triangles[t][next3(i)], q = tin.triangles[t][prev3(i)];
      const Index s = tin.triangles[n][neighbour_slot(tin.neighbours[n], t)];
      const double lb = edge_length(tin, p, q) * signed_dihedral(tin, normals[t], normals[n], p, s);
      h[p] += lb / 4;
      h[q] += lb / 4;
    });
    double f = 0;
    for (double v : h) f += std::fabs(v);
    return f;
  }
  double f = 0;
  for_each_interior_edge(tin, [&](Index t, Index i, Index n) {
    const Index p = tin.triangles[t][next3(i)], q = tin.triangles[t][prev3(i)];
    f += edge_energy(params.kind, params.gamma, edge_length(tin, p, q), normals[t], normals[n]);
  });
  return f;
}

EnergyTable energy_table(const Tin& tin, double gamma) {
  // One pass for all four: normals and lengths once. It runs twice per optimisation, so large TINs
  // sum two halves on two threads (always cut the same way: the sums do not depend on the machine).
  const std::vector<Vec3> normals = triangle_normals(tin);
  const std::size_t nt = tin.triangles.size();
  const bool split = worth_two_threads(nt);
  EnergyTable partial[2];
  in_halves(split, [&](int k) {
    EnergyTable& e = partial[k];
    const HalfRange half = half_of(nt, k, split);
    for_each_interior_edge(
        tin,
        [&](Index t, Index i, Index n) {
          const double l = edge_length(tin, tin.triangles[t][next3(i)], tin.triangles[t][prev3(i)]);
          const Vec3 &a = normals[t], &b = normals[n];
          const double c1 = edge_energy(EnergyKind::Cosine, 1.0, l, a, b);
          const double a1 = edge_energy(EnergyKind::Angle, 1.0, l, a, b);
          e.Fc_g1 += c1;
          e.Fa_g1 += a1;
          e.Fc += bias(c1, gamma);  // [l x]^(1/gamma) = bias of the gamma = 1 energy
          e.Fa += bias(a1, gamma);
        },
        half.begin, half.end);
  });
  if (!split) return partial[0];
  return {partial[0].Fc_g1 + partial[1].Fc_g1, partial[0].Fc + partial[1].Fc, partial[0].Fa_g1 + partial[1].Fa_g1,
          partial[0].Fa + partial[1].Fa};
}

}  // namespace tinopt
