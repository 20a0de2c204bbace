#include "tin_sample.h"

#include <algorithm>
#include <cmath>

namespace tinopt {

std::vector<double> sample_grid(const Tin& tin, const Grid& g) {
  std::vector<double> z(g.nx * g.ny, std::numeric_limits<double>::quiet_NaN());
  if (g.nx == 0 || g.ny == 0) return z;
  for (const Triangle& tri : tin.triangles) {
    const Vec3 &a = tin.vertices[tri[0]], &b = tin.vertices[tri[1]], &c = tin.vertices[tri[2]];
    // Barycentric weights from edge functions in coordinates relative to a (keeps UTM digits).
    const double bx = b.x - a.x, by = b.y - a.y, cx = c.x - a.x, cy = c.y - a.y;
    const double det = bx * cy - by * cx;
    if (det == 0) continue;
    const double lo_x = std::min({a.x, b.x, c.x}), hi_x = std::max({a.x, b.x, c.x});
    const double lo_y = std::min({a.y, b.y, c.y}), hi_y = std::max({a.y, b.y, c.y});
    const long i0 = std::max(0L, static_cast<long>(std::ceil((lo_x - g.x0) / g.dx)));
    const long i1 = std::min(static_cast<long>(g.nx) - 1, static_cast<long>(std::floor((hi_x - g.x0) / g.dx)));
    const long j0 = std::max(0L, static_cast<long>(std::ceil((lo_y - g.y0) / g.dy)));
    const long j1 = std::min(static_cast<long>(g.ny) - 1, static_cast<long>(std::floor((hi_y - g.y0) / g.dy)));
    const double eps = 1e-12;  // relative slack: nodes exactly on an edge are not lost between triangles
    for (long j = j0; j <= j1; ++j) {
      const double py = g.y0 + static_cast<double>(j) * g.dy - a.y;
      for (long i = i0; i <= i1; ++i) {
        const double px = g.x0 + static_cast<double>(i) * g.dx - a.x;
        const double u = (px * cy - py * cx) / det;  // weight of b
        const double v = (bx * py - by * px) / det;  // weight of c
        if (u < -eps || v < -eps || u + v > 1 + eps) continue;
        z[static_cast<std::size_t>(j) * g.nx + static_cast<std::size_t>(i)] = a.z + u * (b.z - a.z) + v * (c.z - a.z);
      }
    }
  }
  return z;
}

}  // namespace tinopt
