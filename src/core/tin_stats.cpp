#include "core/tin_stats.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "core/energy.h"
#include "core/fork_join.h"

namespace tinopt {

TinStats compute_stats(const Tin& tin) {
  TinStats s;
  s.vertices = tin.vertices.size();
  s.faces = tin.triangles.size();
  constexpr double inf = std::numeric_limits<double>::infinity();
  s.min = {inf, inf, inf};
  s.max = {-inf, -inf, -inf};
  for (const Vec3& p : tin.vertices) {
    s.min = {std::min(s.min.x, p.x), std::min(s.min.y, p.y), std::min(s.min.z, p.z)};
    s.max = {std::max(s.max.x, p.x), std::max(s.max.y, p.y), std::max(s.max.z, p.z)};
  }
  if (tin.vertices.empty()) s.min = s.max = {};
  std::size_t boundary = 0;
  long double xy = 0, area = 0;  // long double: millions of small terms
  for (std::size_t t = 0; t < tin.triangles.size(); ++t) {
    const Triangle& tri = tin.triangles[t];
    // Relative to the first corner, so UTM-sized coordinates keep their digits.
    const Vec3 u = tin.vertices[tri[1]] - tin.vertices[tri[0]];
    const Vec3 w = tin.vertices[tri[2]] - tin.vertices[tri[0]];
    const Vec3 c = cross(u, w);
    xy += std::fabs(c.z) / 2;
    area += norm(c) / 2;
    for (Index n : tin.neighbours[t]) boundary += n == kNone;
  }
  s.boundary_edges = boundary;
  s.interior_edges = (3 * s.faces - boundary) / 2;
  s.xy_area = static_cast<double>(xy);
  s.surface_area = static_cast<double>(area);
  return s;
}

DihedralHistogram empty_dihedral_histogram() {
  DihedralHistogram h;
  // Terrain angles are mostly small: fine bins near 0, coarse ones beyond.
  h.edges_deg = {0, 0.5, 1, 2, 5, 10, 20, 45, 90, 180};
  h.counts.assign(h.edges_deg.size() - 1, 0);
  return h;
}

void count_dihedral(DihedralHistogram& h, double deg) {
  ++h.interior_edges;
  h.flat += deg == 0;
  h.max_deg = std::max(h.max_deg, deg);
  const std::size_t b = std::upper_bound(h.edges_deg.begin(), h.edges_deg.end(), deg) - h.edges_deg.begin() - 1;
  h.counts[std::min(b, h.counts.size() - 1)]++;
}

void add_dihedrals(DihedralHistogram& into, const DihedralHistogram& from) {
  into.interior_edges += from.interior_edges;
  into.flat += from.flat;
  into.max_deg = std::max(into.max_deg, from.max_deg);
  for (std::size_t b = 0; b < into.counts.size(); ++b) into.counts[b] += from.counts[b];
}

DihedralHistogram dihedral_histogram(const Tin& tin) {
  DihedralHistogram h = empty_dihedral_histogram();
  // Each normal is computed where an edge needs it (triangle_normal: the bits triangle_normals gives), not kept
  // for the whole TIN: 24 bytes a triangle that set the report's peak at 1 M points. Two halves of the
  // triangles count into their own histograms; sums and a maximum do not depend on the split.
  const std::size_t nt = tin.triangles.size();
  const bool split = worth_two_threads(nt);
  DihedralHistogram part[2] = {h, h};
  in_halves(split, [&](int k) {
    DihedralHistogram& p = part[k];
    const HalfRange r = half_of(nt, k, split);
    auto normal = [&](Index t) {
      const Triangle& c = tin.triangles[t];
      return triangle_normal(tin, c[0], c[1], c[2]);
    };
    for (std::size_t t = r.begin; t < r.end; ++t) {
      bool have = false;
      Vec3 a{};
      for (const Index n : tin.neighbours[t]) {
        if (n == kNone || n <= static_cast<Index>(t)) continue;  // each interior edge from its lower triangle
        if (!have) a = normal(static_cast<Index>(t)), have = true;
        count_dihedral(p, angle_from_gap2(normal_gap2(a, normal(n))) * 180 / std::numbers::pi);
      }
    }
  });
  for (const DihedralHistogram& p : part) add_dihedrals(h, p);
  return h;
}

}  // namespace tinopt
