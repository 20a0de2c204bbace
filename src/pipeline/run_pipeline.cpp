#include "pipeline/run_pipeline.h"
#include "pipeline/run_outputs.h"

#include <sys/resource.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <optional>

#include "contour/contour_interval.h"
#include "pipeline/contour_frame.h"
#include "crs/crs.h"
#include "core/error.h"
#include "crs/frame.h"
#include "io/output_dir.h"
#include "render/render.h"
#include "report/report_html.h"
#include "report/stats_json.h"
#include "core/fork_join.h"
#include "core/spill.h"
#include "core/tin_diff.h"
#include "io/tin_io.h"
#include "core/tin_stats.h"
#include "core/validate.h"

namespace tinopt {

std::size_t peak_memory_bytes() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<std::size_t>(u.ru_maxrss) * 1024;  // Linux reports KiB
}

namespace {

using Clock = RunClock;
using nlohmann::json;

double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

json to_json(const CurveStats& c) {
  return {{"features", c.features}, {"closed", c.closed}, {"vertices", c.vertices}, {"total_length", c.length_m}};
}

json tin_json(const Tin& tin, const std::string& file, const EnergyTable& energies) {
  json j = to_json(compute_stats(tin));
  j["file"] = file;
  j["validation"] = to_json(validate(tin, {.terrain = true, .require_single_boundary = false}));
  j["energies"] = to_json(energies);
  const MetreAreas m = metre_areas(tin);
  if (m.converted) j["metres"] = to_json(m);
  return j;
}

json input_json(const PointReadReport& read, const TriangulateResult& tri, const TriangulateOptions& options,
                const std::string& crs, const GeometryFrame& frame) {
  json files = json::array();
  for (const InputFileReport& f : read.files) files.push_back(input_file_json(f));
  return {{"files", files},
          {"points_read", read.points},
          {"duplicates_merged", tri.duplicates_merged},
          {"duplicate_policy", to_string(options.duplicates)},
          {"hull_slivers_removed", tri.slivers_removed},
          {"tin_vertices", tri.tin.vertices.size()},
          {"crs", crs},
          {"crs_name", crs_name(crs)},
          {"frame", frame.note},
          {"units_note", frame.units_note}};
}

// What the breaklines, boundaries and --max-edge did (docs/report.md); only when one was given.
json constraints_json(const PointsTin& points, const TriangulateOptions& options) {
  const TriangulateResult& t = points.triangulation;
  std::size_t lines = 0;
  for (const ConstraintFileReport& f : points.breaklines) lines += f.lines;
  std::size_t draped_lines = 0;
  for (const ConstraintFileReport& f : points.breaklines) draped_lines += f.lines_2d;
  for (const ConstraintFileReport& f : points.boundary) draped_lines += f.lines_2d;
  return {{"breakline_files", constraint_files_json(points.breaklines)},
          {"boundary_files", constraint_files_json(points.boundary)},
          {"breaklines", lines},
          {"lines_2d_draped", draped_lines},
          {"constrained_edges", t.constrained_edges.size()},
          {"vertices_inserted", t.constraint_vertices},
          {"vertices_splitting_long_segments", t.split_vertices},
          {"vertices_draped", t.draped_vertices},
          {"vertices_on_points", t.constraint_on_points},
          {"crossings", t.intersection_vertices},
          {"crossing_z_spread", t.intersection_z_spread},
          {"points_outside_boundary", t.points_outside},
          {"max_edge", options.max_edge > 0 ? json(options.max_edge) : json()},
          {"max_edge_removed", t.max_edge_removed},
          {"max_edge_kept", t.max_edge_kept}};
}

struct Pictures {
  ReportImages images;
  json info;
};

// The maps show the constraints: breaklines as lines, the boundary of a clipped or trimmed TIN.
MapOptions constraint_map(const Tin& tin, const SourceLines& source) {
  MapOptions m;
  m.boundary = source.boundary;
  for (const std::vector<Index>& chain : source.breaklines) {
    std::vector<Vec3>& line = m.breaklines.emplace_back();
    for (Index v : chain) line.push_back(tin.vertices[v]);
  }
  return m;
}

// What the pictures need of one TIN besides its maps, taken while it is in memory.
struct PictureSamples {
  DifferenceSamples difference;
  DihedralHistogram histogram;
};
PictureSamples picture_samples(const Tin& tin, int px, const EnergyTable& table) {
  DifferenceOptions diff;
  diff.size_px = px;
  return {difference_samples(tin, diff), table.dihedral};
}

// The optimised TIN's maps, then the Delaunay TIN's and the difference map, each TIN's on two threads:
// each picture is drawn by one thread from start to end, so its bytes do not depend on the other.
Pictures draw(TinPair& pair, const PictureSamples (&samples)[2], const RunCurves& c, int px, const SourceLines& source) {
  Pictures p;
  const Tin& any = pair.use(1);  // both have these vertices
  const Window inset = most_changed_window(any, samples[0].difference, samples[1].difference);
  MapOptions wire = constraint_map(any, source);
  wire.size_px = px;
  wire.wireframe = true;
  wire.highlight = {inset};
  MapOptions zoom = constraint_map(any, source);
  zoom.size_px = px;
  zoom.wireframe = true;
  zoom.window = inset;
  MapOptions curves = constraint_map(any, source);
  curves.size_px = px;
  curves.hillshade = false;
  curves.index_interval = c.spec.interval > 0 ? 5 * c.spec.interval : 0;
  DifferenceOptions diff;
  diff.size_px = px;
  diff.highlight = {inset};
  RenderInfo info;
  ReportImages& im = p.images;
  for (int k : {1, 0}) {
    const Tin& tin = pair.use(k);
    // The overview samples the whole TIN at every pixel (on two threads itself when the TIN is large); the
    // other pictures read only the triangles they show.
    in_halves(true, [&](int part) {
      if (part == 0) {
        (k == 0 ? im.wire_delaunay : im.wire_optimized) = render_map_png(tin, {}, wire, k == 0 ? &info : nullptr);
        return;
      }
      (k == 0 ? im.inset_delaunay : im.inset_optimized) = render_map_png(tin, {}, zoom);
      (k == 0 ? im.contours_delaunay : im.contours_optimized) =
          render_map_png(tin, (k == 0 ? c.delaunay : c.optimized).frame, curves);
      // The outline from the Delaunay TIN: the same edges as the optimised TIN's, drawn in its order.
      if (k == 0) im.difference = render_difference_png(tin, samples[0].difference, samples[1].difference, diff);
    });
  }
  p.info["overview_wireframe_skipped"] = info.wireframe_skipped;
  p.info["inset"] = {{"xmin", inset.xmin}, {"ymin", inset.ymin}, {"xmax", inset.xmax}, {"ymax", inset.ymax}};
  im.histogram = render_histogram_chart_png(samples[0].histogram, samples[1].histogram, {});
  return p;
}

// Whether the output CRS puts the vertices somewhere else than the geometry frame (contour_frame.cpp's rule).
bool output_moves_vertices(const GeometryFrame& frame, const std::string& target_crs) {
  return frame.geographic || frame.z_scale != 1 || !target_crs.empty();
}

// zmin and zmax: the heights as written, which set the levels.
RunCurves contour_both(TinPair& pair, double zmin, double zmax, const GeometryFrame& frame, const RunOptions& o,
                       const std::string& target_crs, const ProgressFn& bar) {
  RunCurves c;
  c.spec = o.levels;
  if (c.spec.fixed.empty() && c.spec.interval == 0) c.spec.interval = auto_contour_interval(zmin, zmax);
  c.levels = contour_levels(zmin, zmax, c.spec);
  auto half = [&](double base) {
    return bar ? ProgressFn([&bar, base](double f) { bar(base + f / 2); }) : ProgressFn{};
  };
  c.delaunay = contour_in_frame(pair.use(0), frame, c.levels, o.simplify, target_crs, half(0));
  c.optimized = contour_in_frame(pair.use(1), frame, c.levels, o.simplify, target_crs, half(0.5));
  return c;
}

std::pair<std::string, std::string> write_curves(const RunCurves& c, const RunOptions& o, const std::string& crs,
                                                 const std::string& extension, OutputDir& out) {
  const std::string del_name = "contours-delaunay" + extension, opt_name = "contours-optimized" + extension;
  ContourWriteOptions cw = o.contour_write;
  cw.vector.driver = "";
  cw.vector.crs = crs;
  cw.vector.overwrite = true;
  if (!c.levels.empty()) cw.first_level_number = contour_level_number(c.levels.front(), c.spec);
  write_contours(c.delaunay.output, out.staged(del_name), cw);
  write_contours(c.optimized.output, out.staged(opt_name), cw);
  return {del_name, opt_name};
}

json contours_json(const RunCurves& c, const RunOptions& o, const std::string& crs,
                   const std::pair<std::string, std::string>& files) {
  json j = {{"interval", c.spec.interval > 0 ? json(c.spec.interval) : json()},
            {"offset", c.spec.offset},
            {"levels", c.levels.size()},
            {"first_level", c.levels.empty() ? json() : json(c.levels.front())},
            {"last_level", c.levels.empty() ? json() : json(c.levels.back())},
            {"simplify", o.simplify},
            {"delaunay", to_json(curve_stats(c.delaunay.output, crs))},
            {"optimized", to_json(curve_stats(c.optimized.output, crs))}};
  j["delaunay"]["file"] = files.first;
  j["optimized"]["file"] = files.second;
  return j;
}

// Vertical differences are reported in the output's height unit: the frame may have scaled z.
json difference_json(const TinDifference& diff, double z_scale) {
  return {{"max_abs", diff.max_abs / z_scale},
          {"rms", diff.rms / z_scale},
          {"mean_abs", diff.mean_abs / z_scale},
          {"grid_spacing", diff.grid.dx},
          {"grid_nodes", diff.nodes},
          {"changed_fraction", diff.nodes ? double(diff.changed) / double(diff.nodes) : 0.0},
          {"method", "both TINs sampled on a regular grid in the geometry frame"}};
}

}  // namespace

void write_text(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  if (!out.flush()) throw Error(path + ": cannot write");
}

nlohmann::json input_file_json(const InputFileReport& f) {
  return {{"path", f.path},
          {"format", f.format},
          {"records", f.records},
          {"points", f.points},
          {"dropped", f.dropped},
          {"crs_name", f.crs.empty() ? "" : crs_name(f.crs)},
          {"warnings", f.warnings}};
}

RunResult run_pipeline(const RunOptions& o, const RunHooks& hooks) {
  const Clock::time_point t0 = Clock::now();
  // Everything that can be refused is refused before the long work starts (at() throws for a bad name).
  (void)kTinFormats.at(o.tin_format);
  (void)kVectorFormats.at(o.contour_format);
  if (o.levels.interval < 0) throw Error("the contour interval must be positive");
  if (o.inputs.empty()) throw Error("no input files given");
  const std::string target_crs = o.t_srs.empty() ? std::string() : crs_from_user_input(o.t_srs);
  OutputDir out(o.outdir, o.overwrite);
  RunStages stages(hooks);

  PointsTin points = points_to_tin(o.inputs, o.read, o.triangulate, {.verb = "triangulated and optimised"}, hooks,
                                   o.constraints, kRunMemory);
  stages.add("read", points.read_seconds);
  stages.add("triangulate", points.triangulate_seconds);
  Tin& delaunay = points.triangulation.tin;  // in the geometry frame, like `optimized`

  OptimizeOptions optimize_options = o.optimize;
  const auto& constrained = points.triangulation.constrained_edges;
  optimize_options.locked_edges.insert(optimize_options.locked_edges.end(), constrained.begin(), constrained.end());
  stages.begin("optimize", "");  // the optimiser shows its temperature levels instead of a bar
  // The optimiser works on the Delaunay TIN's own arrays, while its triangles wait on disk: the optimisation
  // is the run's memory peak, and one TIN less there is 72 bytes a point. The vertices come back from the
  // optimiser in their order and bits.
  Parked<Triangle> delaunay_triangles(delaunay.triangles), delaunay_neighbours(delaunay.neighbours);
  Tin optimized = std::move(delaunay);
  const OptimizeReport opt_report = optimize(optimized, optimize_options, hooks.on_level);
  delaunay.vertices = optimized.vertices;
  delaunay.triangles = delaunay_triangles.take();
  delaunay.neighbours = delaunay_neighbours.take();
  delaunay.crs = optimized.crs;
  stages.end();

  TinPair pair(delaunay, optimized, false);  // both fit: the optimiser's peak was higher
  return finish_run(o, points, pair, opt_report, target_crs, out, stages, t0);
}

json constraint_files_json(const std::vector<ConstraintFileReport>& files) {
  json a = json::array();
  for (const ConstraintFileReport& f : files)
    a.push_back({{"path", f.path},
                 {"layer", f.layer},
                 {"features", f.features},
                 {"lines", f.lines},
                 {"lines_2d", f.lines_2d},
                 {"points", f.points},
                 {"dropped", f.dropped},
                 {"crs_note", f.crs_note},
                 {"warnings", f.warnings}});
  return a;
}

std::vector<ConstraintFileReport> constraint_files_from_json(const json& files) {
  std::vector<ConstraintFileReport> out;
  for (const json& f : files) {
    ConstraintFileReport r;
    r.path = f.at("path").get<std::string>();
    r.layer = f.at("layer").get<std::string>();
    r.crs_note = f.at("crs_note").get<std::string>();
    r.features = f.at("features").get<std::size_t>();
    r.lines = f.at("lines").get<std::size_t>();
    r.lines_2d = f.at("lines_2d").get<std::size_t>();
    r.points = f.at("points").get<std::size_t>();
    r.dropped = f.at("dropped").get<std::size_t>();
    r.warnings = f.at("warnings").get<std::vector<std::string>>();
    out.push_back(std::move(r));
  }
  return out;
}

RunResult finish_run(const RunOptions& o, PointsTin& points, TinPair& pair, const OptimizeReport& opt_report,
                     const std::string& target_crs, OutputDir& out, RunStages& stages, RunClock::time_point t0,
                     const RunCurves* given_curves, const nlohmann::json& extra) {
  const std::string tin_ext = kTinFormats.at(o.tin_format).extension;
  const std::string contour_ext = kVectorFormats.at(o.contour_format).extensions[0];
  // The TINs as written, their statistics, and their samples for the comparison and the pictures, one TIN at a
  // time. Both have the same vertices, bit for bit. When the output CRS moves them (lon/lat, a vertical unit,
  // --t_srs), they are moved once, and each TIN lends its triangles to the moved copy while it is written and
  // checked: 24 bytes a point more instead of two whole TINs in the output CRS (144).
  const bool moved = output_moves_vertices(points.frame, target_crs);
  const Tin& first = pair.use(0);
  json input = input_json(points.read, points.triangulation, o.triangulate, points.crs, points.frame);  // its vertices
  Tin written;
  if (moved) {
    written.vertices = first.vertices;
    written = tin_for_output(points, std::move(written), target_crs);
  }
  const std::string out_crs = moved ? written.crs : points.frame.crs;
  const auto [zmin, zmax] = height_range(moved ? written : first);
  const auto [frame_zmin, frame_zmax] = height_range(first);
  const Grid diff_grid = grid_over(first, std::size_t{1} << 22);
  const TinWriteOptions write_options{.overwrite = true, .source = source_lines(points)};
  const double gamma = o.optimize.energy.gamma;
  json tins_json;
  std::vector<double> diff_z[2];
  std::optional<Parked<double>> first_diff;
  PictureSamples samples[2];
  for (int k : {0, 1}) {
    const char* key = k == 0 ? "delaunay" : "optimized";
    const EnergyTable& table = k == 0 ? opt_report.before : opt_report.after;
    Tin& tin = pair.use(k);
    tin.crs = points.frame.crs;  // what restore() would set
    const std::string name = std::string(key) + tin_ext;
    if (moved) {
      written.triangles.swap(tin.triangles);
      written.neighbours.swap(tin.neighbours);
    }
    const Tin& as_written = moved ? written : tin;
    stages.begin("write_tins", "Writing TINs");
    write_tin(as_written, out.staged(name), write_options);
    stages.end();
    stages.begin("stats", "Checking");
    // The optimiser's Table 1 is of these very TINs unless the output CRS moved the vertices.
    tins_json[key] = tin_json(as_written, name, moved ? energy_table(as_written, gamma) : table);
    stages.end();
    if (moved) {
      written.triangles.swap(tin.triangles);
      written.neighbours.swap(tin.neighbours);
    }
    stages.begin("difference", "");
    diff_z[k] = sample_grid(tin, diff_grid);
    if (k == 0) {  // 32 MB on disk while the other TIN is written and checked
      first_diff.emplace(diff_z[0]);
      std::vector<double>().swap(diff_z[0]);
    }
    stages.end();
    if (o.html) {
      stages.begin("render", "");
      samples[k] = picture_samples(tin, o.image_px, table);  // the table's histogram: of this TIN in the frame
      stages.end();
    }
  }
  std::vector<Vec3>().swap(written.vertices);

  const ProgressFn contour_bar = stages.begin("contour", "Contouring");
  RunCurves computed;
  if (!given_curves) computed = contour_both(pair, zmin, zmax, points.frame, o, target_crs, contour_bar);
  const RunCurves& curves = given_curves ? *given_curves : computed;
  stages.end();
  stages.begin("write_contours", "Writing contours");
  const auto curve_files = write_curves(curves, o, out_crs, contour_ext, out);
  stages.end();

  stages.begin("difference", "Comparing");
  diff_z[0] = first_diff->take();
  const TinDifference diff = tin_difference(diff_z[0], diff_z[1], diff_grid, frame_zmax - frame_zmin);
  for (std::vector<double>& z : diff_z) std::vector<double>().swap(z);  // 64 MB the pictures can use
  stages.end();

  json r;
  r["tinopt_version"] = TINOPT_VERSION;
  r["command_line"] = o.command_line;
  r["input"] = std::move(input);
  if (!points.breaklines.empty() || !points.boundary.empty() || o.triangulate.max_edge > 0)
    r["constraints"] = constraints_json(points, o.triangulate);
  r["tins"] = std::move(tins_json);
  r["optimize"] = to_json(opt_report);
  r["contours"] = contours_json(curves, o, out_crs, curve_files);
  r["difference"] = difference_json(diff, points.frame.z_scale);
  for (const auto& [key, value] : extra.items()) r[key] = value;

  Pictures pictures;
  if (o.html) {
    stages.begin("render", "Drawing");
    pictures = draw(pair, samples, curves, o.image_px, source_lines(points));
    r["pictures"] = pictures.info;
    stages.end();
  }
  // The page shows the timings, so it is built with the figures up to here; report.json then adds its own cost.
  r["timings"] = stages.timings(seconds_since(t0));
  r["peak_memory_bytes"] = peak_memory_bytes();
  r["peak_memory_after"] = stages.peaks();
  if (o.html) write_text(out.staged("report.html"), report_html(r, pictures.images));
  r["timings"] = stages.timings(seconds_since(t0));
  write_text(out.staged("report.json"), r.dump(2) + "\n");

  RunResult result;
  result.files = out.commit();
  result.report = std::move(r);
  if (o.html) result.report_html = out.final_path("report.html");
  return result;
}

}  // namespace tinopt
