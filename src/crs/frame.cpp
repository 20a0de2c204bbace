#include "crs/frame.h"

#include <cmath>
#include <cstdio>

#include "crs/crs.h"
#include "core/error.h"
#include "core/number_list.h"
#include "crs/geodesic.h"

namespace tinopt {
GeometryFrame prepare_for_geometry(std::vector<Vec3>& points, const std::string& crs, const FrameOptions& options) {
  LonLatExtent extent;
  if (!crs.empty() && crs_is_geographic(crs)) extent.add(points);
  GeometryFrame f = geometry_frame(crs, extent, options);
  to_frame(f, points);
  return f;
}

GeometryFrame geometry_frame(const std::string& crs, const LonLatExtent& extent, const FrameOptions& options) {
  GeometryFrame f;
  f.crs = crs;
  if (crs.empty()) return f;
  const double v_unit = crs_z_unit_metres(crs);
  if (crs_is_geographic(crs)) {
    f.geographic = true;
    f.metric = extent.frame(crs_ellipsoid(crs));
    f.z_scale = v_unit;
    f.note = "lon/lat: " + options.verb + " in " + describe(f.metric);
    if (v_unit != 1) f.units_note = "vertical unit " + format_number(v_unit) + " m, horizontal metres (the metric frame)";
  } else {
    const double h_unit = crs_linear_unit_metres(crs);
    f.z_scale = v_unit / h_unit;
    if (f.z_scale != 1)
      f.units_note = "vertical unit " + format_number(v_unit) + " m, horizontal unit " + format_number(h_unit) + " m";
  }
  if (!f.units_note.empty()) {
    f.units_note += options.scale_z ? ": z scaled by " + format_number(f.z_scale) + " for geometry" : ": heights kept in their unit";
  }
  if (!options.scale_z) f.z_scale = 1;
  f.metric.z_scale = f.z_scale;
  return f;
}

void to_frame(const GeometryFrame& frame, std::vector<Vec3>& points) {
  if (frame.geographic) {
    to_metric(frame.metric, points);
  } else if (frame.z_scale != 1) {
    for (Vec3& p : points) p.z *= frame.z_scale;
  }
}

namespace {

void to_target(const GeometryFrame& frame, Tin& tin, const std::string& target_crs) {
  tin.crs = frame.crs;
  if (target_crs.empty()) return;
  if (frame.crs.empty()) throw Error("--t_srs needs the input's CRS: the input says nothing, give --crs");
  transform_points(tin.vertices, frame.crs, target_crs);
  tin.crs = target_crs;
}

}  // namespace

void restore(const GeometryFrame& frame, Tin& tin, const std::string& target_crs) {
  if (frame.geographic) {
    from_metric(frame.metric, tin.vertices);
  } else if (frame.z_scale != 1) {
    for (Vec3& p : tin.vertices) p.z /= frame.z_scale;
  }
  to_target(frame, tin, target_crs);
}

void restore_exact(const GeometryFrame& frame, Tin& tin, const std::vector<Vec3>& original,
                   const std::vector<std::int32_t>& vertex_of_input, const std::string& target_crs) {
  std::vector<bool> done(tin.vertices.size(), false);
  const std::size_t n = vertex_of_input.empty() ? tin.vertices.size() : vertex_of_input.size();
  if (n > original.size()) throw Error("restore_exact: fewer original points than TIN vertices");
  for (std::size_t i = 0; i < n; ++i) {
    if (!vertex_of_input.empty() && vertex_of_input[i] < 0) continue;  // dropped (outside a boundary)
    const std::size_t v = vertex_of_input.empty() ? i : static_cast<std::size_t>(vertex_of_input[i]);
    if (done[v]) continue;
    done[v] = true;
    Vec3& p = tin.vertices[v];
    p = {original[i].x, original[i].y, frame.z_scale == 1 ? p.z : p.z / frame.z_scale};
  }
  // Vertices no input point gave (breakline crossings, say) go back the inexact way.
  std::vector<Vec3> added;
  for (std::size_t v = 0; v < done.size(); ++v)
    if (!done[v]) added.push_back(tin.vertices[v]);
  if (!added.empty()) {
    if (frame.geographic) from_metric(frame.metric, added);
    else for (Vec3& p : added) p.z /= frame.z_scale;
    for (std::size_t v = 0, k = 0; v < done.size(); ++v)
      if (!done[v]) tin.vertices[v] = added[k++];
  }
  to_target(frame, tin, target_crs);
}

MetreAreas metre_areas(const Tin& tin) {
  MetreAreas m;
  if (tin.crs.empty()) return m;
  const double v_unit = crs_z_unit_metres(tin.crs);
  if (crs_is_geographic(tin.crs)) {
    const Ellipsoid e = crs_ellipsoid(tin.crs);
    const GeodesicTinAreas g = geodesic_tin_areas(tin, v_unit, e);
    m.converted = true;
    m.xy_area = g.xy_area, m.surface_area = g.surface_area;
    char s[96];
    std::snprintf(s, sizeof s, "geodesic (ellipsoid a %.10g m, 1/f %.10g)", e.a, e.f > 0 ? 1 / e.f : 0.0);
    m.method = s;
    return m;
  }
  const double h = crs_linear_unit_metres(tin.crs);
  if (h == 1 && v_unit == 1) return m;
  m.converted = true;
  long double xy = 0, area = 0;
  for (const Triangle& t : tin.triangles) {
    auto metric = [&](Index i) { return Vec3{tin.vertices[i].x * h, tin.vertices[i].y * h, tin.vertices[i].z * v_unit}; };
    const Vec3 a = metric(t[0]), n = cross(metric(t[1]) - a, metric(t[2]) - a);
    xy += std::abs(n.z) / 2;
    area += norm(n) / 2;
  }
  m.xy_area = static_cast<double>(xy), m.surface_area = static_cast<double>(area);
  m.method = "projected units of " + format_number(h) + " m" + (v_unit != h ? ", vertical units of " + format_number(v_unit) + " m" : "");
  return m;
}

}  // namespace tinopt
