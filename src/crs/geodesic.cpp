#include "crs/geodesic.h"

#include <GeographicLib/Geodesic.hpp>
#include <GeographicLib/PolygonArea.hpp>
#include <cmath>

#include "core/exact_sum.h"
#include "core/fork_join.h"

namespace tinopt {

double geodesic_polygon_area(const std::vector<Vec3>& ring, const Ellipsoid& e) {
  const GeographicLib::Geodesic g(e.a, e.f);
  GeographicLib::PolygonArea poly(g);
  for (const Vec3& p : ring) poly.AddPoint(p.y, p.x);
  double perimeter = 0, area = 0;
  poly.Compute(false, true, perimeter, area);
  return std::abs(area);
}

double geodesic_length(const std::vector<Vec3>& polyline, const Ellipsoid& e) {
  const GeographicLib::Geodesic g(e.a, e.f);
  double total = 0;
  for (std::size_t i = 1; i < polyline.size(); ++i) {
    double s = 0;
    g.Inverse(polyline[i - 1].y, polyline[i - 1].x, polyline[i].y, polyline[i].x, s);
    total += s;
  }
  return total;
}

GeodesicTinAreas geodesic_tin_areas(const Tin& tin, double z_scale, const Ellipsoid& e) {
  GeodesicTinAreas out;
  if (tin.triangles.empty()) return out;
  const GeographicLib::Geodesic g(e.a, e.f);
  MetricFrame frame = metric_frame_for(tin.vertices, e);
  frame.z_scale = z_scale;
  std::vector<Vec3> metric = tin.vertices;
  to_metric(frame, metric);
  // An ellipsoidal area per triangle is slow (GeographicLib), so large TINs take two halves on two threads.
  // The sums are exact (core/exact_sum.h): the same bits in either case.
  const std::size_t nt = tin.triangles.size();
  const bool split = worth_two_threads(nt);
  ExactSum xy[2], surface[2];
  in_halves(split, [&](int k) {
    GeographicLib::PolygonArea poly(g);
    const HalfRange half = half_of(nt, k, split);
    for (std::size_t i = half.begin; i < half.end; ++i) {
      const Triangle& t = tin.triangles[i];
      poly.Clear();
      for (const Index v : t) poly.AddPoint(tin.vertices[v].y, tin.vertices[v].x);
      double perimeter = 0, area = 0;
      poly.Compute(false, true, perimeter, area);
      area = std::abs(area);
      // Slope factor in the frame, with z scaled by the frame's point scale like x and y are, so the
      // slope is the true one (the scale is 0.994..2 in UPS).
      const Vec3 p0 = tin.vertices[t[0]];
      auto dlon = [&](Index v) { return std::remainder(tin.vertices[v].x - p0.x, 360.0); };  // across the antimeridian too
      const Vec3 centroid{p0.x + (dlon(t[1]) + dlon(t[2])) / 3,
                          (p0.y + tin.vertices[t[1]].y + tin.vertices[t[2]].y) / 3, 0};
      const double scale = point_scale(frame, centroid);
      auto at = [&](Index v) { return Vec3{metric[v].x, metric[v].y, metric[v].z * scale}; };
      const Vec3 a = at(t[0]);
      const Vec3 n = cross(at(t[1]) - a, at(t[2]) - a);
      const double plan = std::abs(n.z);
      xy[k].add(area);
      surface[k].add(plan > 0 ? area * (norm(n) / plan) : 0);
    }
  });
  xy[0].add(xy[1]);
  surface[0].add(surface[1]);
  out.xy_area = xy[0].value();
  out.surface_area = surface[0].value();
  return out;
}

}  // namespace tinopt
