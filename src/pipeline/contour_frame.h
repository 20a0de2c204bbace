// Contours of a TIN in whatever CRS it has: computed in the geometry frame (metres for lon/lat, see
// frame.h), so that lon/lat data gets the same curves as its UTM projection, then put back in the
// output CRS with z exactly at the level.
#pragma once
#include <string>
#include <vector>

#include "contour/contour.h"
#include "crs/frame.h"

namespace tinopt {

struct FrameCurves {
  std::vector<ContourLine> frame;   // in the geometry frame (z scaled like the frame's TIN)
  std::vector<ContourLine> output;  // in the output CRS, z = level
};

// Curves of `frame_tin` (already in `frame`) at `levels` given in the output's height unit, simplified
// with `simplify` (frame units, 0: not at all), and restored into target_crs (empty: the input CRS).
FrameCurves contour_in_frame(const Tin& frame_tin, const GeometryFrame& frame, const std::vector<double>& levels,
                             double simplify, const std::string& target_crs = "", const ProgressFn& progress = {});

// The levels as the frame's TIN holds heights (z scaled).
std::vector<double> frame_levels(const GeometryFrame& frame, std::vector<double> levels);

// What contour_in_frame does after contouring: `lines` (in the frame, level_index into `levels`) simplified and
// restored. The tiles' merge calls it on the pieces it joined.
FrameCurves curves_in_frame(std::vector<ContourLine> lines, const GeometryFrame& frame,
                            const std::vector<double>& levels, double simplify, const std::string& target_crs = "");

// For a TIN as read from a file: builds its frame from tin.crs and returns the output curves.
// The curves are in target_crs when it is not empty (--t_srs), else in the TIN's CRS.
std::vector<ContourLine> contour_tin(const Tin& tin, const std::vector<double>& levels, double simplify,
                                     std::string* frame_note = nullptr, const ProgressFn& progress = {},
                                     const std::string& target_crs = "");

// Lines, closed rings, vertices and total length in metres (geodesic for lon/lat, units converted otherwise).
struct CurveStats {
  std::size_t features = 0, closed = 0, vertices = 0;
  double length_m = 0;
};
CurveStats curve_stats(const std::vector<ContourLine>& lines, const std::string& crs);

// Moves points from the frame back to the output CRS, as restore() does for a TIN's vertices.
void restore_points(const GeometryFrame& frame, std::vector<Vec3>& points, const std::string& target_crs = "");

}  // namespace tinopt
