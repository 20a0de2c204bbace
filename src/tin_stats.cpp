#include "tin_stats.h"

#include <algorithm>
#include <cmath>
#include <limits>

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

}  // namespace tinopt
