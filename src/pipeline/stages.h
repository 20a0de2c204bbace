// The stages the commands share: points read and triangulated in the geometry frame (triangulate, run),
// and a TIN file moved into its frame and back (optimize). The library never prints: a stage tells the
// user through StageHooks, and the commands decide what to show.
#pragma once
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "core/progress.h"
#include "core/tin.h"
#include "crs/frame.h"
#include "io/constraint_reader.h"
#include "io/point_reader.h"
#include "triangulate/delaunay.h"

namespace tinopt {

struct StageHooks {
  std::function<void(const std::string&)> message;  // a note or a count ("f.las: 66 of 100 records kept; ...")
  std::function<void(const std::string&)> warning;  // a problem that did not stop the work ("f.las: ...")
  std::function<ProgressFn(const std::string& label)> progress;  // a bar for a labelled step; may be empty
  std::function<void()> step_done;                               // closes the bar of the last step
  // The memory left to the process; empty: the system's own figures (core/memory_available.h).
  std::function<std::optional<std::uint64_t>()> memory_available;
};

// Warns through hooks.warning when a step needs more than the memory left (hooks.memory_available, or the
// system's own figures), in memory_shortfall's words (`remedy` none: free memory or take a larger machine).
// True when it warned.
bool warn_if_short(const StageHooks& hooks, const std::string& step, const std::string& estimate, std::uint64_t need,
                   const char* remedy = nullptr);

// A command's peak memory: bytes a point (a TIN has about two triangles a point) plus a fixed part for the
// program and its libraries. Measured with /usr/bin/time on the road of bench/run_stages.sh, default
// settings (docs/architecture.md), rounded up by about 5 %.
struct MemoryNeed {
  const char* command = nullptr;  // "tinopt run"; none: no check
  std::size_t bytes_per_point = 0, fixed_bytes = 0;
  const char* remedy = nullptr;   // what the user can do; none: free memory or take a larger machine
  const char* unit = "points";     // what it counts: the points read, or a TIN's vertices
};
inline constexpr std::size_t kProgramBytes = std::size_t{64} << 20;  // measured 40 MB
// 238 at 1 M points, 237 at 10 M; the optimiser sets the peak.
inline constexpr MemoryNeed kRunMemory{
    "tinopt run", 250, kProgramBytes, "free some, run it on a larger machine, or in tiles: tinopt tiles plan, docs/scale.md"};
// 207 at 1 M points; the triangulation stage of run: 220 at 10 M.
inline constexpr MemoryNeed kTriangulateMemory{"tinopt triangulate", 230, kProgramBytes};
// 260 at 1 M points (the default anneal; greedy 245).
inline constexpr MemoryNeed kOptimizeMemory{"tinopt optimize", 270, kProgramBytes, nullptr, "vertices"};

// warn_if_short for a command of `points` points (or vertices): its `need`, less the `held` bytes it has already
// taken (what it read). Called before the long work, instead of being killed midway. `source` names the input.
bool warn_if_memory_short(const StageHooks& hooks, const std::string& source, std::size_t points, std::size_t held,
                          const MemoryNeed& need);

// Files of lines and polygons the TIN must follow (io/constraint_reader.h).
struct ConstraintFiles {
  std::vector<std::string> breaklines;  // each a line layer; 3D lines keep their heights, 2D ones are draped
  std::vector<std::string> boundary;    // each a polygon layer; the TIN is clipped to it, holes are voids
  bool empty() const { return breaklines.empty() && boundary.empty(); }
};

// Points read and triangulated in the geometry frame, with what it takes to write the TIN back out.
struct PointsTin {
  std::vector<ConstraintFileReport> breaklines, boundary;  // what each constraint file gave
  PointReadReport read;
  std::string crs;                  // the points' CRS (WKT; "" when unknown)
  GeometryFrame frame;
  std::vector<Vec3> original;       // the points as read, for lon/lat input only (it comes back bit for bit)
  TriangulateResult triangulation;  // its tin is in the frame
  double read_seconds = 0, triangulate_seconds = 0;
};

// read_points, then prepare_for_geometry, then the constraint files read in the points' CRS and moved into
// the same frame, then triangulate. Reader warnings, what each filter dropped, the frame's notes, what
// the constraints did and, before the triangulation, whether the command's `need` fits (warn_if_memory_short)
// go to the hooks. A triangulation that fails (too few or collinear points) is an Error that names the input
// files and what their filters dropped.
PointsTin points_to_tin(const std::vector<std::string>& inputs, const PointReadOptions& read,
                        const TriangulateOptions& triangulate, const FrameOptions& frame,
                        const StageHooks& hooks = {}, const ConstraintFiles& constraints = {},
                        const MemoryNeed& need = {});

// The constraint files read in out.crs and moved into out.frame, then `outline` (the input's raster outline,
// in out.crs) as the boundary unless a boundary file was given. What each gave goes to out.breaklines and
// out.boundary, and to the hooks.
Constraints read_constraints(const ConstraintFiles& files, std::vector<ConstraintLine> outline, const std::string& input,
                             PointsTin& out, const StageHooks& hooks);

// `tin` (the vertices of points.triangulation.tin, any connectivity) in the input CRS, or in target_crs
// when it is not empty.
Tin tin_for_output(const PointsTin& points, Tin tin, const std::string& target_crs = "");

// The breaklines (as TIN vertex chains) and, when the TIN was clipped or trimmed, its boundary, for the
// writers that keep them (LandXML); the vertex numbers hold for every TIN of these points.
SourceLines source_lines(const PointsTin& points);

// A TIN read from a file, with its vertices moved into the geometry frame; the originals are kept.
struct FramedTin {
  Tin tin;
  GeometryFrame frame;
  std::vector<Vec3> original;
};
FramedTin tin_into_frame(Tin tin, const FrameOptions& frame, const StageHooks& hooks = {});

// `tin` (the vertices of framed.tin, any connectivity) with the original vertices back, bit for bit, in
// target_crs when it is not empty. Throws Error when target_crs is given and the TIN has no CRS.
Tin tin_for_output(const FramedTin& framed, Tin tin, const std::string& target_crs = "");

}  // namespace tinopt
