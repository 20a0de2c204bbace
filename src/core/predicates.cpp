#include "core/predicates.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

namespace tinopt::detail {

int orient2d_exact(double ax, double ay, double bx, double by, double cx, double cy) {
  using K = CGAL::Exact_predicates_inexact_constructions_kernel;
  const CGAL::Orientation o = CGAL::orientation(K::Point_2(ax, ay), K::Point_2(bx, by), K::Point_2(cx, cy));
  return o == CGAL::LEFT_TURN ? 1 : o == CGAL::RIGHT_TURN ? -1 : 0;
}

}  // namespace tinopt::detail

namespace tinopt {

int incircle(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  using K = CGAL::Exact_predicates_inexact_constructions_kernel;
  const CGAL::Oriented_side s = CGAL::side_of_oriented_circle(K::Point_2(a.x, a.y), K::Point_2(b.x, b.y),
                                                              K::Point_2(c.x, c.y), K::Point_2(d.x, d.y));
  return s == CGAL::ON_POSITIVE_SIDE ? 1 : s == CGAL::ON_NEGATIVE_SIDE ? -1 : 0;
}

}  // namespace tinopt
