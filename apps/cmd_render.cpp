// tinopt render TIN -o IMAGE.{png,svg,pdf} [--hillshade] [--tint] [--wireframe] [--contours [-i H]] ...
#include <cstdio>

#include "io/atomic_file.h"
#include "commands.h"
#include "contour/contour.h"
#include "contour/contour_interval.h"
#include "core/error.h"
#include "render/render.h"
#include "io/tin_io.h"
#include "core/tin_stats.h"

namespace tinopt::cli {
namespace {

struct RenderArgs {
  std::string input;
  std::string output;
  bool hillshade = false;  // a flag: with none of the layers given, run_render draws MapOptions' hillshade
  bool tint = false;
  bool wireframe = false;
  bool contours = false;
  double interval = 0;
  int size = MapOptions{}.size_px;
  std::string window;
  bool overwrite = false;
  bool quiet = false;
};

void run_render(const RenderArgs& a) {
  image_format_from_path(a.output);  // fail on a bad extension or window before reading anything
  MapOptions o;
  if (!a.window.empty()) o.window = parse_window(a.window);
  if (a.size < 16 || a.size > 16384) throw Error("--size " + std::to_string(a.size) + ": want 16 to 16384 pixels");
  check_output_path(a.output, a.overwrite);

  const Tin tin = read_tin(a.input);
  o.size_px = a.size;
  o.tint = a.tint;
  o.wireframe = a.wireframe;
  o.hillshade = a.hillshade || !(a.tint || a.wireframe || a.contours);  // a picture of something by default
  std::vector<ContourLine> lines;
  double interval = a.interval;
  if (a.contours) {
    const TinStats s = compute_stats(tin);
    if (interval <= 0) interval = auto_contour_interval(s.min.z, s.max.z);
    ContourLevels spec;
    spec.interval = interval;
    lines = contour(tin, contour_levels(s.min.z, s.max.z, spec));
    o.index_interval = 5 * interval;
  }
  const RenderInfo info = render_map(tin, lines, o, a.output, a.overwrite);
  for (const std::string& w : info.warnings) std::fprintf(stderr, "tinopt: warning: %s\n", w.c_str());
  if (!a.quiet) {
    std::fprintf(stderr, "tinopt: %d x %d image of %zu triangles written to %s", info.size.width, info.size.height,
                 tin.triangles.size(), a.output.c_str());
    if (a.wireframe && !info.wireframe_skipped) std::fprintf(stderr, "; %zu edges drawn", info.edges_drawn);
    if (a.contours) std::fprintf(stderr, "; %zu contour lines, interval %g", info.contour_lines, interval);
    std::fprintf(stderr, "\n");
  }
}

}  // namespace

void add_render_command(CLI::App& app) {
  auto args = std::make_shared<RenderArgs>();
  CLI::App* cmd = app.add_subcommand("render", "Top-view picture of a TIN: hillshade, tint, wireframe, contours");
  cmd->add_option("tin", args->input, "TIN file (" + tin_extensions(true) + ")")->required();
  cmd->add_option("-o,--output", args->output, "Image (" + join(kImageFormats.names(".")) + ")")->required();
  cmd->add_flag("--hillshade", args->hillshade, "Grey hillshade, light from the north-west (the default layer)");
  cmd->add_flag("--tint", args->tint, "Hypsometric colours (under the hillshade when both are given)");
  cmd->add_flag("--wireframe", args->wireframe,
                "Triangle edges (skipped above " + std::to_string(MapOptions{}.max_edges) + " edges in the window)");
  cmd->add_flag("--contours", args->contours, "Contour lines; every 5th interval thicker");
  cmd->add_option("-i,--interval", args->interval, "Contour interval (default: a round one giving about 30 levels)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--size", args->size, "Longest image side in pixels")->capture_default_str();
  cmd->add_option("--window", args->window, "World window xmin,ymin,xmax,ymax (default: the TIN's extent)");
  cmd->add_flag("--overwrite", args->overwrite, "Replace an existing output file");
  cmd->add_flag("-q,--quiet", args->quiet, "No summary on stderr");
  cmd->callback([args] { run_render(*args); });
}

}  // namespace tinopt::cli
