// The coordinate frame geometry runs in: what triangulate / optimize / contour call around their work.
//
// prepare_for_geometry looks at the cloud's CRS: for lon/lat it projects the points, in place, into a
// metric frame (metric_frame.h); for a projected CRS whose vertical unit differs from the horizontal
// one (metres and US survey feet) it records z_scale = vertical unit / horizontal unit, so that slopes
// and normals are true. restore (or restore_exact) puts the TIN back in the input CRS; with a target CRS
// (--t_srs) it then transforms the vertices there and sets tin.crs.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "crs/metric_frame.h"
#include "core/tin.h"

namespace tinopt {

struct GeometryFrame {
  std::string crs;             // the input CRS (WKT, may be empty)
  bool geographic = false;     // the points were lon/lat and are now in `metric`
  MetricFrame metric{};        // valid when geographic
  double z_scale = 1;          // applied to z by prepare_for_geometry (when scale_z), undone by restore
  std::string note;            // one line for the user ("lon/lat: triangulated in UTM zone 32N"), or ""
  std::string units_note;      // "vertical unit 0.3048 m, horizontal 1 m: z scaled by ..." or ""
};

struct FrameOptions {
  bool scale_z = true;         // false: leave z alone (2D Delaunay does not need it)
  std::string verb = "triangulated";  // for the note
};

// Projects `points` (in CRS `crs`) into the frame geometry should run in, in place.
GeometryFrame prepare_for_geometry(std::vector<Vec3>& points, const std::string& crs, const FrameOptions& options = {});

// The frame prepare_for_geometry chooses for points of this extent (read only for a lon/lat CRS), without
// the points: for inputs read one file at a time (tiles plan), which then go through to_frame.
GeometryFrame geometry_frame(const std::string& crs, const LonLatExtent& extent, const FrameOptions& options = {});

// Other points in the input CRS (breaklines, boundaries) moved into the same frame, in place.
void to_frame(const GeometryFrame& frame, std::vector<Vec3>& points);

// Back to the input CRS (inverse projection and z scale), then to target_crs when it is not empty; sets tin.crs.
void restore(const GeometryFrame& frame, Tin& tin, const std::string& target_crs = "");

// As restore, but the vertices' x, y are copied bit for bit from the original points (the TIN's vertex v
// came from the first input point i with vertex_of_input[i] == v; empty vertex_of_input: i == v; < 0: point i
// was dropped), so a lon/lat input comes back exactly. z is the TIN's, unscaled. Vertices that no input point
// gave (added by breaklines) are restored as restore() does.
void restore_exact(const GeometryFrame& frame, Tin& tin, const std::vector<Vec3>& original,
                   const std::vector<std::int32_t>& vertex_of_input, const std::string& target_crs = "");

// A TIN's areas in square metres whatever its CRS: geodesic for lon/lat, units² for projected CRSs.
struct MetreAreas {
  bool converted = false;  // false: the TIN's units are already metres (or the CRS is unknown)
  double xy_area = 0, surface_area = 0;  // m²
  std::string method;      // "geodesic on WGS 84", "projected units of 0.3048006096 m"
};
MetreAreas metre_areas(const Tin& tin);

}  // namespace tinopt
