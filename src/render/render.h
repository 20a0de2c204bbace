// Pictures of TINs: top-view maps (hillshade, hypsometric tint, wireframe, contours), the difference map
// of two TINs over the same vertices, and the dihedral-angle histogram chart.
//
// Conventions: a map is a top view of a Window in world coordinates, x right and y up, the same scale on
// both axes; the image's longest side is size_px pixels and its aspect is the window's. Pixel (i, j) has
// its centre at world (xmin + (i + 0.5) / s, ymax - (j + 0.5) / s), s = size_px / longest window side.
// Every picture can go to a file (PNG, SVG or PDF by extension, written atomically) or to PNG bytes in
// memory (for embedding in a report page). In SVG and PDF one pixel is one point; the shaded layers are
// embedded as an image, the lines and text stay vectors.
#pragma once
#include <cstddef>
#include <string>
#include <vector>

#include "contour/contour.h"
#include "core/enum_table.h"
#include "core/tin.h"
#include "core/tin_sample.h"
#include "core/tin_stats.h"

namespace tinopt {

// World rectangle [xmin, xmax] x [ymin, ymax]; empty() when it has no area (then: the TIN's extent).
struct Window {
  double xmin = 0, ymin = 0, xmax = 0, ymax = 0;
  double width() const { return xmax - xmin; }
  double height() const { return ymax - ymin; }
  bool empty() const { return !(xmax > xmin && ymax > ymin); }
};

// The XY bounding box of the TIN's vertices grown by margin x its longest side on every side (a TIN of
// zero extent gets a 1 x 1 window); throws Error for a TIN without vertices.
Window tin_window(const Tin& tin, double margin = 0.03);

// "xmin,ymin,xmax,ymax"; throws Error naming the text when it is not four numbers or has no area.
Window parse_window(const std::string& text);

struct ImageSize {
  int width = 0, height = 0;
};
// Longest side size_px (>= 1), the other one from the window's aspect (at least 1 pixel).
ImageSize image_size(const Window& window, int size_px);

enum class ImageFormat { Png, Svg, Pdf };
struct ImageFormatInfo {
  ImageFormat value;
  const char* name;       // the extension without its dot
  const char* words;      // for messages
};
inline constexpr auto kImageFormats = name_table<ImageFormatInfo>(
    "image format", {{ImageFormat::Png, "png", "PNG"}, {ImageFormat::Svg, "svg", "SVG"}, {ImageFormat::Pdf, "pdf", "PDF"}});
static_assert(kImageFormats.indexed());
constexpr const auto& names_of(ImageFormat) { return kImageFormats; }
// From the extension (.png, .svg, .pdf; case-insensitive); throws Error naming the path otherwise.
ImageFormat image_format_from_path(const std::string& path);

// What happened while drawing, for the caller to report.
struct RenderInfo {
  ImageSize size;
  std::size_t edges_drawn = 0;       // wireframe edges inside the window
  bool wireframe_skipped = false;    // too many edges in the window (see MapOptions::max_edges)
  std::size_t contour_lines = 0;     // polylines that reach into the window
  double max_difference = 0;         // difference map: the largest |z_b - z_a| sampled
  std::vector<std::string> warnings; // one line each
};

struct MapOptions {
  Window window;               // empty: tin_window(tin)
  int size_px = 1024;          // longest side of the image
  bool hillshade = true;       // grey, per triangle from its normal (flat shading is exact for a TIN); when
                               // the triangles in the window are smaller than 2 x 2 pixels, from the surface
                               // sampled at the pixel centres (central differences) so they don't alias
  bool tint = false;           // hypsometric colours under the hillshade
  bool wireframe = false;      // every edge once, thin dark lines
  std::size_t max_edges = 200000;  // more edges than this in the window: the wireframe is skipped
  double azimuth_deg = 315;    // light from the north-west (GDAL's default), clockwise from north
  double altitude_deg = 45;
  double z_factor = 1;         // vertical exaggeration for the shading
  double index_interval = 0;   // contours: levels that are multiples of this are index contours (thicker);
                               // 0: every 5th level by ContourLine::level_index
  std::vector<Window> highlight;  // rectangles outlined on top (the zoom inset's place on the overview)
  bool scale_bar = true;
  // A constrained TIN's lines on top of the layers: breaklines (polylines, kBreaklineColour) and the TIN's
  // boundary loops (kBoundaryColour).
  std::vector<std::vector<Vec3>> breaklines;
  bool boundary = false;
};

// The map of `tin` with `contours` (drawn when not empty) on top of the chosen layers.
RenderInfo render_map(const Tin& tin, const std::vector<ContourLine>& contours, const MapOptions& options,
                      const std::string& path, bool overwrite = false);
std::string render_map_png(const Tin& tin, const std::vector<ContourLine>& contours, const MapOptions& options,
                           RenderInfo* info = nullptr);

struct DifferenceOptions {
  Window window;               // empty: tin_window(a)
  int size_px = 1024;          // longest side of the map part; a legend strip is added on the right
  double vmax = 0;             // top of the colour scale in metres; 0: the largest difference sampled
  std::string label = "|z_opt \u2212 z_del| (m)";  // above the colour bar
  std::vector<Window> highlight;
  bool scale_bar = true;
  bool outline = true;          // the TIN's boundary as a thin grey line
};

// |z_b - z_a| at every pixel centre (both TINs sampled), a sequential colour ramp from difference_colour(0)
// (no difference, also below 1e-9 of the height range: rounding) to difference_colour(1) (vmax or more),
// and a colour bar with its scale in metres. Pixels outside either TIN show the background.
RenderInfo render_difference(const Tin& a, const Tin& b, const DifferenceOptions& options, const std::string& path,
                             bool overwrite = false);
std::string render_difference_png(const Tin& a, const Tin& b, const DifferenceOptions& options,
                                  RenderInfo* info = nullptr);
// The same pictures and window from each TIN's samples, taken while that TIN was in memory, for two TINs
// that are not in memory together (tiles merge). Both TINs have the same vertices, so `a` may be either.
struct DifferenceSamples {
  Grid window_grid;            // most_changed_window's grid
  std::vector<double> window;  // at its nodes
  std::vector<double> pixels;  // at the difference picture's pixel centres
  double height_span = 0;
};
DifferenceSamples difference_samples(const Tin& tin, const DifferenceOptions& options, std::size_t grid_nodes = 65536);
// `a`: the TIN whose outline is drawn (the Delaunay TIN's, the same edges as the optimised TIN's in another order).
std::string render_difference_png(const Tin& a, const DifferenceSamples& sa, const DifferenceSamples& sb,
                                  const DifferenceOptions& options, RenderInfo* info = nullptr);
Window most_changed_window(const Tin& a, const DifferenceSamples& sa, const DifferenceSamples& sb, double fraction = 0.125);
// Width of the legend strip render_difference adds to the right of a map of longest side size_px.
int difference_legend_width(int size_px);

// A window of `fraction` of the TIN's extent on each axis (the extent's aspect) around the area where the
// two TINs over the same vertices differ most: the largest sum of |z_b - z_a| over a coarse grid of about
// `grid_nodes` nodes. Identical TINs: the window at the centre of the extent.
Window most_changed_window(const Tin& a, const Tin& b, double fraction = 0.125, std::size_t grid_nodes = 65536);

struct ChartOptions {
  int width = 900, height = 520;
  std::string title = "Dihedral angles of the interior edges";
  std::string label_a = "Delaunay", label_b = "optimised";
  bool log_scale = true;  // counts span orders of magnitude: the few steep edges are what changes
};

// Grouped bars per bin, series a (before) and b (after); both histograms must have the same bins.
RenderInfo render_histogram_chart(const DihedralHistogram& a, const DihedralHistogram& b, const ChartOptions& options,
                                  const std::string& path, bool overwrite = false);
std::string render_histogram_chart_png(const DihedralHistogram& a, const DihedralHistogram& b,
                                       const ChartOptions& options);

}  // namespace tinopt
