#include "pipeline/contour_frame.h"

#include <cmath>

#include "contour/contour_simplify.h"
#include "crs/crs.h"
#include "crs/geodesic.h"

namespace tinopt {

void restore_points(const GeometryFrame& frame, std::vector<Vec3>& points, const std::string& target_crs) {
  Tin carrier;
  carrier.vertices = std::move(points);
  restore(frame, carrier, target_crs);
  points = std::move(carrier.vertices);
}

FrameCurves contour_in_frame(const Tin& frame_tin, const GeometryFrame& frame, const std::vector<double>& levels,
                             double simplify, const std::string& target_crs, const ProgressFn& progress) {
  return curves_in_frame(contour(frame_tin, frame_levels(frame, levels), progress), frame, levels, simplify, target_crs);
}

std::vector<double> frame_levels(const GeometryFrame& frame, std::vector<double> levels) {
  for (double& z : levels) z *= frame.z_scale;
  return levels;
}

FrameCurves curves_in_frame(std::vector<ContourLine> lines, const GeometryFrame& frame,
                            const std::vector<double>& levels, double simplify, const std::string& target_crs) {
  FrameCurves c;
  c.frame = std::move(lines);
  if (simplify > 0) c.frame = simplify_contours(std::move(c.frame), simplify);
  c.output = c.frame;
  const bool moved = frame.geographic || frame.z_scale != 1 || !target_crs.empty();
  for (ContourLine& line : c.output) {
    line.level = levels[line.level_index];
    if (moved) restore_points(frame, line.points, target_crs);
    for (Vec3& p : line.points) p.z = line.level;
  }
  return c;
}

std::vector<ContourLine> contour_tin(const Tin& tin, const std::vector<double>& levels, double simplify,
                                     std::string* frame_note, const ProgressFn& progress,
                                     const std::string& target_crs) {
  Tin frame_tin;
  frame_tin.triangles = tin.triangles;
  frame_tin.neighbours = tin.neighbours;
  frame_tin.vertices = tin.vertices;
  const GeometryFrame frame = prepare_for_geometry(frame_tin.vertices, tin.crs, {.verb = "contoured"});
  if (frame_note) *frame_note = frame.note;
  return contour_in_frame(frame_tin, frame, levels, simplify, target_crs, progress).output;
}

CurveStats curve_stats(const std::vector<ContourLine>& lines, const std::string& crs) {
  const bool geographic = crs_is_geographic(crs);
  const double unit = geographic ? 1 : crs_linear_unit_metres(crs);
  const Ellipsoid ellipsoid = crs_ellipsoid(crs);
  CurveStats c;
  c.features = lines.size();
  for (const ContourLine& line : lines) {
    c.closed += line.closed;
    c.vertices += line.points.size();
    if (geographic) {
      c.length_m += geodesic_length(line.points, ellipsoid);
    } else {
      for (std::size_t k = 1; k < line.points.size(); ++k)
        c.length_m += std::hypot(line.points[k].x - line.points[k - 1].x, line.points[k].y - line.points[k - 1].y) * unit;
    }
  }
  return c;
}

}  // namespace tinopt
