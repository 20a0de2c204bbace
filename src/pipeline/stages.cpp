#include "pipeline/stages.h"

#include <chrono>
#include <iterator>

#include "core/error.h"
#include "core/memory_available.h"
#include "crs/crs.h"

namespace tinopt {
namespace {

double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

// Runs one labelled step with its progress bar.
template <class F>
auto step(const StageHooks& hooks, const std::string& label, F&& work) {
  const ProgressFn bar = hooks.progress ? hooks.progress(label) : ProgressFn{};
  struct Done {
    const StageHooks& h;
    ~Done() {
      if (h.step_done) h.step_done();
    }
  } done{hooks};
  return work(bar);
}

// "66 of 100 records kept; dropped: 34 class", or "" when nothing was dropped.
std::string drops_line(const InputFileReport& file) {
  std::string drops;
  for (const auto& [why, n] : file.dropped)
    if (n > 0) drops += (drops.empty() ? "" : ", ") + std::to_string(n) + " " + why;
  if (drops.empty()) return {};
  return std::to_string(file.points) + " of " + std::to_string(file.records) + " records kept; dropped: " + drops;
}

// "a.las (66 of 100 records kept; dropped: 34 class), b.xyz": the inputs a failure is about.
std::string inputs_named(const PointReadReport& read) {
  std::string text;
  for (const InputFileReport& f : read.files) {
    const std::string drops = drops_line(f);
    text += (text.empty() ? "" : ", ") + f.path + (drops.empty() ? "" : " (" + drops + ")");
  }
  return text;
}

// The constraint files, in the points' CRS, moved into their frame; what each gave goes to the hooks.
Constraints read_constraint_files(const ConstraintFiles& files, PointsTin& out, const StageHooks& hooks) {
  Constraints c;
  auto read = [&](const std::string& path, bool boundary) {
    ConstraintFileReport report;
    std::vector<ConstraintLine> lines = boundary ? read_boundary(path, out.crs, &report) : read_breaklines(path, out.crs, &report);
    for (ConstraintLine& l : lines) to_frame(out.frame, l.points);
    std::vector<ConstraintLine>& to = boundary ? c.boundary : c.breaklines;
    to.insert(to.end(), std::make_move_iterator(lines.begin()), std::make_move_iterator(lines.end()));
    if (hooks.warning)
      for (const std::string& w : report.warnings) hooks.warning(w);
    if (hooks.message)
      hooks.message(path + ": " + std::to_string(report.lines) + (boundary ? " rings" : " lines") + " of " +
                    std::to_string(report.points) + " points from layer " + report.layer +
                    (report.lines_2d ? " (" + std::to_string(report.lines_2d) + " 2D: heights from the TIN)" : "") +
                    (report.crs_note.empty() ? "" : "; " + report.crs_note));
    (boundary ? out.boundary : out.breaklines).push_back(std::move(report));
  };
  for (const std::string& f : files.breaklines) read(f, false);
  for (const std::string& f : files.boundary) read(f, true);
  return c;
}

// The input's own outline (a raster's valid pixels) as the boundary, unless --boundary gives one.
void use_outline(std::vector<ConstraintLine> outline, const std::string& input, Constraints& c, PointsTin& out,
                 const StageHooks& hooks) {
  if (outline.empty()) return;
  if (!c.boundary.empty()) {
    if (hooks.message) hooks.message(input + ": clipped to --boundary instead of the outline of its valid pixels");
    return;
  }
  ConstraintFileReport report;
  report.path = input;
  report.layer = "outline of the valid pixels";
  report.features = report.lines = outline.size();
  for (ConstraintLine& ring : outline) {
    report.points += ring.points.size();
    to_frame(out.frame, ring.points);
  }
  c.boundary = std::move(outline);
  if (hooks.message)
    hooks.message(input + ": clipped to the outline of its valid pixels (" + std::to_string(report.lines) + " ring" +
                  (report.lines == 1 ? "" : "s") + " of " + std::to_string(report.points) + " pixel centres)");
  out.boundary.push_back(std::move(report));
}

// One line for what the constraints and --max-edge changed, or nothing.
void tell_constraints(const TriangulateResult& r, const std::function<void(const std::string&)>& message) {
  std::string s;
  auto add = [&](std::size_t n, const std::string& what) {
    if (n > 0) s += (s.empty() ? "" : ", ") + std::to_string(n) + " " + what;
  };
  add(r.constrained_edges.size(), "constrained edges");
  add(r.constraint_vertices, "vertices added by the lines");
  add(r.split_vertices, "of them splitting segments longer than --max-edge");
  add(r.draped_vertices, "draped on the TIN");
  add(r.intersection_vertices, "crossings of lines (height: the mean of the lines')");
  add(r.points_outside, "points outside the boundary dropped");
  add(r.max_edge_removed, "triangles removed by --max-edge");
  add(r.max_edge_kept, "longer ones kept to keep every point in a manifold TIN");
  add(r.slivers_removed, "hull slivers removed (--sliver-ratio)");
  if (!s.empty()) message(s);
}

}  // namespace

Constraints read_constraints(const ConstraintFiles& files, std::vector<ConstraintLine> outline, const std::string& input,
                             PointsTin& out, const StageHooks& hooks) {
  Constraints c = read_constraint_files(files, out, hooks);
  use_outline(std::move(outline), input, c, out, hooks);
  return c;
}

bool warn_if_short(const StageHooks& hooks, const std::string& step, const std::string& estimate, std::uint64_t need,
                   const char* remedy) {
  if (!hooks.warning) return false;
  const std::optional<std::uint64_t> left = hooks.memory_available ? hooks.memory_available() : memory_available();
  const std::string w = memory_shortfall(step, estimate, need, left, remedy ? remedy : kMoreMemory);
  if (!w.empty()) hooks.warning(w);
  return !w.empty();
}

bool warn_if_memory_short(const StageHooks& hooks, const std::string& source, std::size_t points, std::size_t held,
                          const MemoryNeed& need) {
  if (!need.command) return false;
  const std::uint64_t peak = std::uint64_t{points} * need.bytes_per_point + need.fixed_bytes;
  return warn_if_short(hooks, source + ": " + need.command + " of " + std::to_string(points) + " " + need.unit,
                       "its estimate: " + std::to_string(need.bytes_per_point) + " bytes a point, less what it holds now",
                       peak - std::min(peak, std::uint64_t{held}), need.remedy);
}

PointsTin points_to_tin(const std::vector<std::string>& inputs, const PointReadOptions& read,
                        const TriangulateOptions& triangulate_options, const FrameOptions& frame_options,
                        const StageHooks& hooks, const ConstraintFiles& constraint_files, const MemoryNeed& need) {
  PointsTin out;
  auto t = std::chrono::steady_clock::now();
  PointCloud cloud = step(hooks, "Reading points", [&](const ProgressFn& bar) {
    return read_points(inputs, read, &out.read, bar);
  });
  out.read_seconds = seconds_since(t);
  for (const InputFileReport& f : out.read.files) {
    if (hooks.warning)
      for (const std::string& w : f.warnings) hooks.warning(f.path + ": " + w);
    const std::string drops = drops_line(f);
    if (hooks.message && !drops.empty()) hooks.message(f.path + ": " + drops);
  }
  if (hooks.message && cloud.lonlat_named && cloud.crs.empty())
    hooks.message("note: the columns are named lon/lat but no CRS is known: give --crs EPSG:4326 to triangulate in metres");

  out.crs = cloud.crs;
  if (crs_is_geographic(cloud.crs)) out.original = cloud.points;  // lon/lat comes back exactly as read
  out.frame = prepare_for_geometry(cloud.points, cloud.crs, frame_options);
  if (hooks.message && !out.frame.note.empty()) hooks.message(out.frame.note);
  if (hooks.message && !out.frame.units_note.empty()) hooks.message("note: " + out.frame.units_note);

  Constraints constraints = read_constraints(constraint_files, std::move(cloud.outline), inputs.front(), out, hooks);
  // The points are read and held; what the command builds from them is still to come.
  const std::string source =
      inputs.front() + (inputs.size() > 1 ? " and " + std::to_string(inputs.size() - 1) + " more" : std::string());
  warn_if_memory_short(hooks, source, cloud.points.size(),
                       (cloud.points.capacity() + out.original.capacity()) * sizeof(Vec3), need);

  t = std::chrono::steady_clock::now();
  try {
    out.triangulation = step(hooks, "Triangulating", [&](const ProgressFn& bar) {
      return triangulate(std::move(cloud.points), constraints, triangulate_options, bar);
    });
  } catch (const Error& e) {
    throw Error(inputs_named(out.read) + ": " + e.what());
  }
  out.triangulate_seconds = seconds_since(t);
  if (hooks.message) tell_constraints(out.triangulation, hooks.message);
  return out;
}

SourceLines source_lines(const PointsTin& points) {
  const TriangulateResult& t = points.triangulation;
  return {.breaklines = t.breakline_vertices,
          .boundary = !points.breaklines.empty() || !points.boundary.empty() || t.max_edge_removed > 0};
}

Tin tin_for_output(const PointsTin& points, Tin tin, const std::string& target_crs) {
  if (points.frame.geographic)
    restore_exact(points.frame, tin, points.original, points.triangulation.vertex_of_input, target_crs);
  else
    restore(points.frame, tin, target_crs);
  return tin;
}

FramedTin tin_into_frame(Tin tin, const FrameOptions& frame_options, const StageHooks& hooks) {
  FramedTin out;
  out.original = tin.vertices;
  out.frame = prepare_for_geometry(tin.vertices, tin.crs, frame_options);
  if (hooks.message && !out.frame.note.empty()) hooks.message(out.frame.note);
  if (hooks.message && !out.frame.units_note.empty()) hooks.message("note: " + out.frame.units_note);
  out.tin = std::move(tin);
  return out;
}

Tin tin_for_output(const FramedTin& framed, Tin tin, const std::string& target_crs) {
  tin.vertices = framed.original;  // the stages change only the connectivity
  tin.crs = framed.frame.crs;
  if (!target_crs.empty()) {
    if (tin.crs.empty()) throw Error("--t_srs needs the TIN's CRS, and it has none");
    transform_points(tin.vertices, tin.crs, target_crs);
    tin.crs = target_crs;
  }
  return tin;
}

}  // namespace tinopt
