// The paper's per-edge energies (eqs. 1-4) and Dyn et al.'s curvature functional, as plain functions.
//
//   E^c_e = [l_e (1 - cos a_e)]^(1/gamma)   (eq. 2)      E^a_e = [l_e a_e]^(1/gamma)   (eq. 1)
//   F = sum over interior edges (eqs. 3, 4); boundary edges count 0.
//   curvature: sum over vertices of |1/4 sum_{e at v} l_e b_e|, b_e the signed dihedral angle.
// a_e is the angle between the unit normals of the two triangles at e.
#pragma once
#include <cmath>
#include <vector>

#include "core/enum_table.h"
#include "core/tin.h"
#include "core/tin_stats.h"

namespace tinopt {

enum class EnergyKind { Cosine, Angle, Curvature };
inline constexpr auto kEnergyKinds = name_table<EnumName<EnergyKind>>(
    "energy", {{EnergyKind::Cosine, "c", "[l(1-cos a)]^(1/g)"},
               {EnergyKind::Angle, "alpha", "[l a]^(1/g)"},
               {EnergyKind::Curvature, "curvature", "Dyn et al."}});
static_assert(kEnergyKinds.indexed());
constexpr const auto& names_of(EnergyKind) { return kEnergyKinds; }

struct EnergyParams {
  EnergyKind kind = EnergyKind::Cosine;
  double gamma = 4.0;
};

// Below this |n0 - n1|^2 (an angle of 1e-10 rad) two faces are coplanar: the difference is rounding
// noise of the normals, which the 1/gamma root would otherwise inflate into a real-looking energy.
inline constexpr double kCoplanarNormalGap2 = 1e-20;

// A triangle whose doubled area is below kSliver * (longest edge)^2 (smallest angle under ~1e-4 rad)
// has no trustworthy normal: it counts as degenerate, is never created, and adds no energy. Without this
// the optimiser threads slivers through nearly collinear crease points, whose noise normals it can exploit.
inline constexpr double kSliver = 1e-4;

// |n0 - n1|^2, snapped to zero for coplanar faces.
inline double normal_gap2(const Vec3& n0, const Vec3& n1) {
  const Vec3 d = n0 - n1;
  const double g = dot(d, d);
  return g < kCoplanarNormalGap2 ? 0.0 : g;
}

// Dihedral angle from the normal gap: 2 asin(|d|/2), accurate for small angles where acos is not.
inline double angle_from_gap2(double gap2) { return 2.0 * std::asin(std::min(1.0, std::sqrt(gap2) / 2.0)); }

inline double bias(double x, double gamma) {
  if (x <= 0) return 0;
  return gamma == 1.0 ? x : gamma == 2.0 ? std::sqrt(x) : gamma == 4.0 ? std::sqrt(std::sqrt(x)) : std::pow(x, 1.0 / gamma);
}

inline bool is_zero(const Vec3& v) { return v.x == 0 && v.y == 0 && v.z == 0; }

// Energy of an interior edge of 3D length `length` between faces with unit normals n0, n1 (c or alpha).
// A degenerate face (zero normal, see triangle_normal) contributes nothing.
inline double edge_energy(EnergyKind kind, double gamma, double length, const Vec3& n0, const Vec3& n1) {
  if (is_zero(n0) || is_zero(n1)) return 0;
  const double g = normal_gap2(n0, n1);
  if (g == 0) return 0;
  const double x = kind == EnergyKind::Cosine ? g / 2.0 : angle_from_gap2(g);  // 1 - cos a = |n0 - n1|^2 / 2
  return bias(length * x, gamma);
}

// Unit normal of triangle (a, b, c), computed from its corners in a canonical rotation (smallest index
// first) so that the same triangle always gets the same bits however it is stored. Zero when degenerate
// (see kSliver).
Vec3 triangle_normal(const Tin& tin, Index a, Index b, Index c);
// The same, and the triangle's thickness: 2 area / (longest edge)^2, its height over its longest edge.
Vec3 triangle_normal(const Tin& tin, Index a, Index b, Index c, double& thickness);
// The same, with the rotation decided by number[a], number[b], number[c] instead of a, b, c: the bits that
// triangle_normal gives in that numbering (of which `tin` is a renumbered copy).
Vec3 triangle_normal(const Tin& tin, Index a, Index b, Index c, const std::vector<Index>& number);

// triangle_normal of every triangle. Large TINs are done in two halves on two threads (each normal
// depends only on its triangle, so the result is the same either way).
std::vector<Vec3> triangle_normals(const Tin& tin);

// 3D length of edge (a, b), computed in a canonical order so (a, b) and (b, a) agree to the bit.
inline double edge_length(const Tin& tin, Index a, Index b) {
  const Vec3 d = a < b ? tin.vertices[b] - tin.vertices[a] : tin.vertices[a] - tin.vertices[b];
  return norm(d);
}

// Signed dihedral angle at edge (p, q) between the face with normal np and the face whose far corner is s:
// positive where the surface is convex (a ridge), negative where concave (a valley); 0 for a degenerate face.
double signed_dihedral(const Tin& tin, const Vec3& np, const Vec3& nq, Index p, Index s);

// The whole functional, computed from scratch (for reports and to check the local updates). The c and alpha
// energies are exact sums (core/exact_sum.h): the same bits in any triangle order.
double total_energy(const Tin& tin, const EnergyParams& params);

// Table 1 of the paper for one TIN: F^c and F^a at gamma = 1 and at the chosen gamma. Each is the exact sum
// of its terms, rounded once, so it does not depend on the triangle order or the threads. With `number`,
// `tin` is a renumbered copy (the optimiser's Hilbert order) and the normals take their rotation from the
// original numbering: the table has the bits of energy_table of the original TIN, computed in the copy's
// cache-friendly order.
struct EnergyTable {
  double Fc_g1 = 0, Fc = 0, Fa_g1 = 0, Fa = 0;
  DihedralHistogram dihedral = empty_dihedral_histogram();  // dihedral_histogram(tin), from the same pass
};
EnergyTable energy_table(const Tin& tin, double gamma, const std::vector<Index>* number = nullptr);

}  // namespace tinopt
