// Exact geometric predicates in the XY plane. A floating-point filter answers the common case inline;
// only near-degenerate inputs fall through to CGAL's exact arithmetic (predicates.cpp).
#pragma once
#include <cmath>
#include <limits>

#include "core/vec3.h"

namespace tinopt {

namespace detail {
int orient2d_exact(double ax, double ay, double bx, double by, double cx, double cy);
}

// +1 if a, b, c turn counter-clockwise in XY, -1 if clockwise, 0 if collinear. Exact for all doubles.
inline int orient2d(const Vec3& a, const Vec3& b, const Vec3& c) {
  const double detl = (a.x - c.x) * (b.y - c.y);
  const double detr = (a.y - c.y) * (b.x - c.x);
  const double det = detl - detr;
  // Shewchuk's static error bound for this evaluation order ("ccwerrboundA").
  constexpr double eps = std::numeric_limits<double>::epsilon() / 2;
  constexpr double bound = (3.0 + 16.0 * eps) * eps;
  const double err = bound * (std::fabs(detl) + std::fabs(detr));
  if (det > err) return 1;
  if (-det > err) return -1;
  return detail::orient2d_exact(a.x, a.y, b.x, b.y, c.x, c.y);
}

// +1 if d lies inside the circle through a, b, c (counter-clockwise in XY), -1 outside, 0 on it. Exact
// (CGAL's filtered predicate); the tiles use it to prove a triangle final (pipeline/tiles.h).
int incircle(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d);

}  // namespace tinopt
