#include "core/tin_stats.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "core/energy.h"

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

DihedralHistogram dihedral_histogram(const Tin& tin) {
  DihedralHistogram h;
  // Terrain angles are mostly small: fine bins near 0, coarse ones beyond.
  h.edges_deg = {0, 0.5, 1, 2, 5, 10, 20, 45, 90, 180};
  h.counts.assign(h.edges_deg.size() - 1, 0);
  const std::vector<Vec3> normals = triangle_normals(tin);
  for_each_interior_edge(tin, [&](Index t, Index, Index n) {
    ++h.interior_edges;
    const double deg = angle_from_gap2(normal_gap2(normals[t], normals[n])) * 180 / std::numbers::pi;
    h.flat += deg == 0;
    h.max_deg = std::max(h.max_deg, deg);
    std::size_t k = std::upper_bound(h.edges_deg.begin(), h.edges_deg.end(), deg) - h.edges_deg.begin() - 1;
    h.counts[std::min(k, h.counts.size() - 1)]++;
  });
  return h;
}

}  // namespace tinopt
