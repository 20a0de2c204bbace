#include "pipeline/run_pipeline.h"

#include <sys/resource.h>

#include <chrono>
#include <cmath>
#include <fstream>

#include "contour/contour_interval.h"
#include "pipeline/contour_frame.h"
#include "crs/crs.h"
#include "core/error.h"
#include "crs/frame.h"
#include "io/output_dir.h"
#include "render/render.h"
#include "report/report_html.h"
#include "report/stats_json.h"
#include "core/tin_diff.h"
#include "io/tin_io.h"
#include "core/tin_stats.h"
#include "core/validate.h"

namespace tinopt {
namespace {

using Clock = std::chrono::steady_clock;
using nlohmann::json;

double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// Stage timer: the wall time of each stage goes into the report's "timings".
class Stages {
 public:
  explicit Stages(const RunHooks& hooks) : hooks_(hooks) {}
  ProgressFn begin(const std::string& name, const std::string& label) {
    name_ = name;
    start_ = Clock::now();
    return hooks_.progress && !label.empty() ? hooks_.progress(label) : ProgressFn{};
  }
  void end() {
    timings_[name_] = timings_.value(name_, 0.0) + seconds_since(start_);
    if (hooks_.stage_done) hooks_.stage_done();
  }
  json timings(double total) const {
    json t = timings_;
    t["total"] = total;
    return t;
  }

 private:
  const RunHooks& hooks_;
  std::string name_;
  Clock::time_point start_;
  json timings_ = json::object();
};

std::size_t peak_memory_bytes() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<std::size_t>(u.ru_maxrss) * 1024;  // Linux reports KiB
}

void write_text(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  if (!out.flush()) throw Error(path + ": cannot write");
}

json to_json(const CurveStats& c) {
  return {{"features", c.features}, {"closed", c.closed}, {"vertices", c.vertices}, {"total_length", c.length_m}};
}

json tin_json(const Tin& tin, const std::string& file, double gamma) {
  json j = to_json(compute_stats(tin));
  j["file"] = file;
  j["validation"] = to_json(validate(tin, {.terrain = true, .require_single_boundary = false}));
  j["energies"] = to_json(energy_table(tin, gamma));
  const MetreAreas m = metre_areas(tin);
  if (m.converted) j["metres"] = to_json(m);
  return j;
}

json input_json(const PointReadReport& read, const TriangulateResult& tri, const TriangulateOptions& options,
                const std::string& crs, const GeometryFrame& frame) {
  json files = json::array();
  for (const InputFileReport& f : read.files)
    files.push_back({{"path", f.path},
                     {"format", f.format},
                     {"records", f.records},
                     {"points", f.points},
                     {"dropped", f.dropped},
                     {"crs_name", f.crs.empty() ? "" : crs_name(f.crs)},
                     {"warnings", f.warnings}});
  return {{"files", files},
          {"points_read", read.points},
          {"duplicates_merged", tri.duplicates_merged},
          {"duplicate_policy", to_string(options.duplicates)},
          {"tin_vertices", tri.tin.vertices.size()},
          {"crs", crs},
          {"crs_name", crs_name(crs)},
          {"frame", frame.note},
          {"units_note", frame.units_note}};
}

struct Pictures {
  ReportImages images;
  json info;
};

Pictures draw(const Tin& del, const Tin& opt, const FrameCurves& del_curves, const FrameCurves& opt_curves,
              const ContourLevels& spec, int px) {
  Pictures p;
  const Window inset = most_changed_window(del, opt);
  MapOptions wire;
  wire.size_px = px;
  wire.wireframe = true;
  wire.highlight = {inset};
  RenderInfo info;
  p.images.wire_delaunay = render_map_png(del, {}, wire, &info);
  p.info["overview_wireframe_skipped"] = info.wireframe_skipped;
  p.images.wire_optimized = render_map_png(opt, {}, wire);
  MapOptions zoom;
  zoom.size_px = px;
  zoom.wireframe = true;
  zoom.window = inset;
  p.images.inset_delaunay = render_map_png(del, {}, zoom);
  p.images.inset_optimized = render_map_png(opt, {}, zoom);
  p.info["inset"] = {{"xmin", inset.xmin}, {"ymin", inset.ymin}, {"xmax", inset.xmax}, {"ymax", inset.ymax}};
  MapOptions curves;
  curves.size_px = px;
  curves.hillshade = false;
  curves.index_interval = spec.interval > 0 ? 5 * spec.interval : 0;
  p.images.contours_delaunay = render_map_png(del, del_curves.frame, curves);
  p.images.contours_optimized = render_map_png(opt, opt_curves.frame, curves);
  DifferenceOptions diff;
  diff.size_px = px;
  diff.highlight = {inset};
  p.images.difference = render_difference_png(del, opt, diff);
  p.images.histogram = render_histogram_chart_png(dihedral_histogram(del), dihedral_histogram(opt), {});
  return p;
}

}  // namespace

RunResult run_pipeline(const RunOptions& o, const RunHooks& hooks) {
  const Clock::time_point t0 = Clock::now();
  auto say = [&](const std::string& s) {
    if (hooks.message) hooks.message(s);
  };
  // Everything that can be refused is refused before the long work starts.
  const std::string tin_ext = kTinFormats.at(o.tin_format).extension;
  const std::string contour_ext = kVectorFormats.at(o.contour_format).extensions[0];
  if (o.levels.interval < 0) throw Error("the contour interval must be positive");
  if (o.inputs.empty()) throw Error("no input files given");
  const std::string target_crs = o.t_srs.empty() ? std::string() : crs_from_user_input(o.t_srs);
  OutputDir out(o.outdir, o.overwrite);
  Stages stages(hooks);

  PointReadReport read_report;
  PointCloud cloud;
  {
    const ProgressFn bar = stages.begin("read", "Reading points");
    cloud = read_points(o.inputs, o.read, &read_report, bar);
    stages.end();
  }
  for (const InputFileReport& f : read_report.files)
    for (const std::string& w : f.warnings) say("warning: " + f.path + ": " + w);
  std::vector<Vec3> original;
  if (crs_is_geographic(cloud.crs)) original = cloud.points;
  const GeometryFrame frame = prepare_for_geometry(cloud.points, cloud.crs, {.verb = "triangulated and optimised"});
  if (!frame.note.empty()) say(frame.note);
  if (!frame.units_note.empty()) say("note: " + frame.units_note);

  TriangulateResult tri;
  {
    const ProgressFn bar = stages.begin("triangulate", "Triangulating");
    tri = triangulate(std::move(cloud.points), o.triangulate, bar);
    stages.end();
  }
  Tin opt = tri.tin;
  OptimizeReport opt_report;
  {
    stages.begin("optimize", "");  // the optimiser shows its temperature levels instead of a bar
    opt_report = optimize(opt, o.optimize, hooks.on_level);
    stages.end();
  }
  // The TINs as written: in the input CRS (lon/lat exactly as read), or in --t_srs.
  auto to_output = [&](Tin t) {
    if (frame.geographic)
      restore_exact(frame, t, original, tri.vertex_of_input, target_crs);
    else
      restore(frame, t, target_crs);
    return t;
  };
  const std::string del_name = "delaunay" + tin_ext, opt_name = "optimized" + tin_ext;
  const Tin del_out = to_output(tri.tin);
  Tin opt_out;  // the same vertices, bit for bit: only the connectivity differs
  opt_out.vertices = del_out.vertices;
  opt_out.triangles = opt.triangles;
  opt_out.neighbours = opt.neighbours;
  opt_out.crs = del_out.crs;
  stages.begin("write_tins", "Writing TINs");
  write_tin(del_out, out.staged(del_name), {.overwrite = true});
  write_tin(opt_out, out.staged(opt_name), {.overwrite = true});
  stages.end();

  // Height curves of both TINs at the same levels.
  const auto [zmin, zmax] = height_range(del_out);
  ContourLevels spec = o.levels;
  if (spec.fixed.empty() && spec.interval == 0) spec.interval = auto_contour_interval(zmin, zmax);
  const std::vector<double> levels = contour_levels(zmin, zmax, spec);
  FrameCurves del_curves, opt_curves;
  {
    const ProgressFn bar = stages.begin("contour", "Contouring");
    auto half = [&](double base) {
      return bar ? ProgressFn([&bar, base](double f) { bar(base + f / 2); }) : ProgressFn{};
    };
    del_curves = contour_in_frame(tri.tin, frame, levels, o.simplify, target_crs, half(0));
    opt_curves = contour_in_frame(opt, frame, levels, o.simplify, target_crs, half(0.5));
    stages.end();
  }
  const std::string del_curves_name = "contours-delaunay" + contour_ext;
  const std::string opt_curves_name = "contours-optimized" + contour_ext;
  {
    stages.begin("write_contours", "Writing contours");
    ContourWriteOptions cw = o.contour_write;
    cw.vector.driver = "";
    cw.vector.crs = del_out.crs;
    cw.vector.overwrite = true;
    if (!levels.empty()) cw.first_level_number = contour_level_number(levels.front(), spec);
    write_contours(del_curves.output, out.staged(del_curves_name), cw);
    write_contours(opt_curves.output, out.staged(opt_curves_name), cw);
    stages.end();
  }

  stages.begin("difference", "Comparing");
  const TinDifference diff = tin_difference(tri.tin, opt, grid_over(tri.tin, std::size_t{1} << 22));
  stages.end();

  json r;
  r["tinopt_version"] = TINOPT_VERSION;
  r["command_line"] = o.command_line;
  r["input"] = input_json(read_report, tri, o.triangulate, cloud.crs, frame);
  stages.begin("stats", "Checking");
  r["tins"] = {{"delaunay", tin_json(del_out, del_name, o.optimize.energy.gamma)},
               {"optimized", tin_json(opt_out, opt_name, o.optimize.energy.gamma)}};
  stages.end();
  r["optimize"] = to_json(opt_report);
  r["contours"] = {{"interval", spec.interval > 0 ? json(spec.interval) : json()},
                   {"offset", spec.offset},
                   {"levels", levels.size()},
                   {"first_level", levels.empty() ? json() : json(levels.front())},
                   {"last_level", levels.empty() ? json() : json(levels.back())},
                   {"simplify", o.simplify},
                   {"delaunay", to_json(curve_stats(del_curves.output, del_out.crs))},
                   {"optimized", to_json(curve_stats(opt_curves.output, opt_out.crs))}};
  r["contours"]["delaunay"]["file"] = del_curves_name;
  r["contours"]["optimized"]["file"] = opt_curves_name;
  const double zs = frame.z_scale;
  r["difference"] = {{"max_abs", diff.max_abs / zs},
                     {"rms", diff.rms / zs},
                     {"mean_abs", diff.mean_abs / zs},
                     {"grid_spacing", diff.grid.dx},
                     {"grid_nodes", diff.nodes},
                     {"changed_fraction", diff.nodes ? double(diff.changed) / double(diff.nodes) : 0.0},
                     {"method", "both TINs sampled on a regular grid in the geometry frame"}};

  Pictures pictures;
  if (o.html) {
    stages.begin("render", "Drawing");
    pictures = draw(tri.tin, opt, del_curves, opt_curves, spec, o.image_px);
    r["pictures"] = pictures.info;
    stages.end();
  }
  // The page shows the timings, so it is built with the figures up to here; report.json then adds its own cost.
  r["timings"] = stages.timings(seconds_since(t0));
  r["peak_memory_bytes"] = peak_memory_bytes();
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
