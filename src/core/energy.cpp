#include "core/energy.h"

#include <algorithm>
#include <array>
#include <numbers>
#include <vector>

#include "core/exact_sum.h"
#include "core/fork_join.h"

namespace tinopt {

Vec3 triangle_normal(const Tin& tin, Index a, Index b, Index c) {
  double thickness;
  return triangle_normal(tin, a, b, c, thickness);
}

namespace {

// The normal of (a, b, c) as given, a first: callers rotate the corners into their canonical order.
Vec3 normal_from(const Tin& tin, Index a, Index b, Index c, double& thickness) {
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

// Rotates (a, b, c), keeping its orientation, so that the corner of the smallest key leads.
void smallest_first(Index& a, Index& b, Index& c, Index ka, Index kb, Index kc) {
  if (kb < ka && kb < kc) {
    const Index t = a;
    a = b, b = c, c = t;
  } else if (kc < ka && kc < kb) {
    const Index t = c;
    c = b, b = a, a = t;
  }
}

}  // namespace

Vec3 triangle_normal(const Tin& tin, Index a, Index b, Index c, double& thickness) {
  smallest_first(a, b, c, a, b, c);  // one bit pattern per oriented triangle
  return normal_from(tin, a, b, c, thickness);
}

Vec3 triangle_normal(const Tin& tin, Index a, Index b, Index c, const std::vector<Index>& number) {
  smallest_first(a, b, c, number[a], number[b], number[c]);
  double thickness;
  return normal_from(tin, a, b, c, thickness);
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
  ExactSum f;
  for_each_interior_edge(tin, [&](Index t, Index i, Index n) {
    const Index p = tin.triangles[t][next3(i)], q = tin.triangles[t][prev3(i)];
    f.add(edge_energy(params.kind, params.gamma, edge_length(tin, p, q), normals[t], normals[n]));
  });
  return f.value();
}

EnergyTable energy_table(const Tin& tin, double gamma, const std::vector<Index>* number) {
  // One pass for all four. The normals come a block of triangles at a time, not as a table of the whole TIN
  // (24 bytes a triangle at the merge's peak); a neighbour past the block gets its normal computed, with the
  // same bits. Large TINs sum two halves on two threads; the sums are exact, so neither cut shows.
  constexpr std::size_t kBlock = std::size_t{1} << 13;
  const std::size_t nt = tin.triangles.size();
  const bool split = worth_two_threads(nt);
  auto normal_of = [&](std::size_t t) {
    const Triangle& tri = tin.triangles[t];
    return number ? triangle_normal(tin, tri[0], tri[1], tri[2], *number) : triangle_normal(tin, tri[0], tri[1], tri[2]);
  };
  std::array<ExactSum, 4> partial[2];  // Fc_g1, Fc, Fa_g1, Fa
  DihedralHistogram dihedral[2] = {empty_dihedral_histogram(), empty_dihedral_histogram()};
  in_halves(split, [&](int k) {
    std::array<ExactSum, 4>& e = partial[k];
    const HalfRange half = half_of(nt, k, split);
    std::vector<Vec3> block;
    for (std::size_t lo = half.begin; lo < half.end; lo += kBlock) {
      const std::size_t hi = std::min(half.end, lo + kBlock);
      block.resize(hi - lo);
      for (std::size_t t = lo; t < hi; ++t) block[t - lo] = normal_of(t);
      for_each_interior_edge(
          tin,
          [&](Index t, Index i, Index n) {
            // edge_length and edge_energy are symmetric to the bit, so the term does not depend on which
            // of the two triangles comes first.
            const double l = edge_length(tin, tin.triangles[t][next3(i)], tin.triangles[t][prev3(i)]);
            const auto un = static_cast<std::size_t>(n);
            const Vec3& a = block[static_cast<std::size_t>(t) - lo];
            const Vec3 b = un < hi ? block[un - lo] : normal_of(un);
            // edge_energy's two gamma = 1 energies, from one gap and one angle, which the histogram counts too.
            const double g = normal_gap2(a, b), angle = angle_from_gap2(g);
            count_dihedral(dihedral[k], angle * 180 / std::numbers::pi);
            const bool none = is_zero(a) || is_zero(b) || g == 0;
            const double c1 = none ? 0 : bias(l * (g / 2.0), 1.0);
            const double a1 = none ? 0 : bias(l * angle, 1.0);
            e[0].add(c1);
            e[1].add(bias(c1, gamma));  // [l x]^(1/gamma) = bias of the gamma = 1 energy
            e[2].add(a1);
            e[3].add(bias(a1, gamma));
          },
          lo, hi);
    }
  });
  if (split) {
    for (int c = 0; c < 4; ++c) partial[0][c].add(partial[1][c]);
    add_dihedrals(dihedral[0], dihedral[1]);
  }
  return {partial[0][0].value(), partial[0][1].value(), partial[0][2].value(), partial[0][3].value(), std::move(dihedral[0])};
}

}  // namespace tinopt
