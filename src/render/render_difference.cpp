// The difference map of two TINs over the same vertices, and the window where they differ most.
#include <algorithm>
#include <cmath>

#include "render/render.h"
#include "render/render_cairo.h"
#include "core/tin_sample.h"

namespace tinopt {
namespace {

using namespace render_detail;

// Height span of a TIN (0 without vertices): the scale of rounding noise between two TINs.
double height_span(const Tin& tin) {
  if (tin.vertices.empty()) return 0;
  const auto [lo, hi] = height_range(tin);
  return hi - lo;
}

// The pixel centres of the frame as a grid, rows going up (sample_grid's order).
Grid pixel_grid(const Frame& f) {
  Grid g;
  g.x0 = f.wx(0.5);
  g.y0 = f.wy(f.height - 0.5);
  g.dx = g.dy = 1 / f.scale;
  g.nx = static_cast<std::size_t>(f.width);
  g.ny = static_cast<std::size_t>(f.height);
  return g;
}

// |z_b - z_a| at the pixel centres of the frame, rows from the top; NaN outside either TIN. Differences
// below `noise` (rounding between two storages of the same triangle) count as 0.
std::vector<double> difference_pixels(const std::vector<double>& za, const std::vector<double>& zb, const Frame& f,
                                      double noise) {
  const Grid g = pixel_grid(f);
  std::vector<double> d(za.size());
  for (std::size_t j = 0; j < g.ny; ++j)
    for (std::size_t i = 0; i < g.nx; ++i) {
      const std::size_t k = j * g.nx + i;
      double v = std::abs(zb[k] - za[k]);  // NaN stays NaN
      if (v <= noise) v = 0;
      d[(g.ny - 1 - j) * g.nx + i] = v;
    }
  return d;
}

// most_changed_window's coarse grid of square cells over the extent.
Grid window_grid(const Window& box, std::size_t grid_nodes) {
  const double cell = std::sqrt(box.width() * box.height() / static_cast<double>(std::max<std::size_t>(grid_nodes, 16)));
  Grid g;
  g.dx = g.dy = cell > 0 ? cell : 1;
  g.nx = static_cast<std::size_t>(std::ceil(box.width() / g.dx)) + 1;
  g.ny = static_cast<std::size_t>(std::ceil(box.height() / g.dy)) + 1;
  g.x0 = box.xmin;
  g.y0 = box.ymin;
  return g;
}

Window changed_window(const Window& box, const Grid& g, const std::vector<double>& za, const std::vector<double>& zb,
                      double noise, double fraction) {
  fraction = std::clamp(fraction, 1e-6, 1.0);
  const double ww = box.width() * fraction, wh = box.height() * fraction;
  // Summed-area table of |z_b - z_a| (0 outside), so every window's sum costs four look-ups.
  const std::size_t nx = g.nx, ny = g.ny;
  std::vector<double> sat((nx + 1) * (ny + 1), 0.0);
  for (std::size_t j = 0; j < ny; ++j)
    for (std::size_t i = 0; i < nx; ++i) {
      double v = std::abs(zb[j * nx + i] - za[j * nx + i]);
      if (!(v > noise)) v = 0;
      sat[(j + 1) * (nx + 1) + i + 1] = v + sat[j * (nx + 1) + i + 1] + sat[(j + 1) * (nx + 1) + i] - sat[j * (nx + 1) + i];
    }
  const std::size_t kx = std::clamp<std::size_t>(static_cast<std::size_t>(std::lround(ww / g.dx)), 1, nx);
  const std::size_t ky = std::clamp<std::size_t>(static_cast<std::size_t>(std::lround(wh / g.dy)), 1, ny);
  double best = 0;
  std::size_t bi = 0, bj = 0;
  for (std::size_t j = 0; j + ky <= ny; ++j)
    for (std::size_t i = 0; i + kx <= nx; ++i) {
      const double s = sat[(j + ky) * (nx + 1) + i + kx] - sat[j * (nx + 1) + i + kx] - sat[(j + ky) * (nx + 1) + i] +
                       sat[j * (nx + 1) + i];
      if (s > best) best = s, bi = i, bj = j;
    }
  double cx = (box.xmin + box.xmax) / 2, cy = (box.ymin + box.ymax) / 2;
  if (best > 0) {
    // Centre of the best block of nodes; the window is then kept inside the extent.
    cx = g.x0 + (static_cast<double>(bi) + static_cast<double>(kx - 1) / 2) * g.dx;
    cy = g.y0 + (static_cast<double>(bj) + static_cast<double>(ky - 1) / 2) * g.dy;
  }
  cx = std::clamp(cx, box.xmin + ww / 2, box.xmax - ww / 2);
  cy = std::clamp(cy, box.ymin + wh / 2, box.ymax - wh / 2);
  return {cx - ww / 2, cy - wh / 2, cx + ww / 2, cy + wh / 2};
}

struct Legend {
  double vmax;
  std::string label;
};

void draw_colour_bar(cairo_t* cr, double x0, int height, int longest, const Legend& l) {
  const double u = ui_scale(longest);
  const double top = 40 * u, bottom = height - 24 * u, bar_w = 18 * u, x = x0 + 14 * u;
  if (bottom - top < 20) return;
  cairo_pattern_t* grad = cairo_pattern_create_linear(0, bottom, 0, top);
  for (int k = 0; k <= 16; ++k) {
    const Rgb c = difference_colour(k / 16.0);
    cairo_pattern_add_color_stop_rgb(grad, k / 16.0, c.r, c.g, c.b);
  }
  cairo_rectangle(cr, x, top, bar_w, bottom - top);
  cairo_set_source(cr, grad);
  cairo_fill_preserve(cr);
  cairo_pattern_destroy(grad);
  set_colour(cr, kTextColour);
  cairo_set_line_width(cr, 0.8 * u);
  cairo_stroke(cr);
  // Ticks at round values; the top one is labelled with the exact maximum when it is not round.
  const double vmax = l.vmax > 0 ? l.vmax : 1;
  const double step = nice_floor(vmax / 4);
  const double font = 11 * u;
  for (double v = 0; v <= vmax * (1 + 1e-9); v += step) {
    const double y = bottom - (bottom - top) * v / vmax;
    cairo_move_to(cr, x + bar_w, y);
    cairo_line_to(cr, x + bar_w + 4 * u, y);
    cairo_stroke(cr);
    if (l.vmax > 0 || v == 0) draw_text(cr, x + bar_w + 6 * u, y + font * 0.35, format_number(v), font);
    if (l.vmax <= 0) break;  // identical TINs: only "0"
  }
  draw_text(cr, x0 + 8 * u, 14 * u, l.label, 10 * u);
  if (l.vmax > 0) draw_text(cr, x0 + 8 * u, 27 * u, "max " + format_number(l.vmax) + " m", 10 * u);
}

Frame difference_frame(const Tin& a, const DifferenceOptions& o) {
  return make_frame(o.window.empty() ? tin_window(a) : o.window, o.size_px);
}

void draw_difference(cairo_t* cr, const Frame& f, const Tin& a, const std::vector<double>& za,
                     const std::vector<double>& zb, double noise, const DifferenceOptions& o, RenderInfo& info) {
  const std::vector<double> d = difference_pixels(za, zb, f, noise);
  double dmax = 0;
  for (double v : d)
    if (v > dmax) dmax = v;  // NaN compares false
  info.max_difference = dmax;
  const double vmax = o.vmax > 0 ? o.vmax : dmax;
  Raster r(f.width, f.height);
  for (std::size_t k = 0; k < d.size(); ++k)
    if (!std::isnan(d[k])) r.pixels[k] = to_pixel(difference_colour(vmax > 0 ? d[k] / vmax : 0));
  r.paint(cr);
  const double u = ui_scale(std::max(f.width, f.height));
  if (o.outline) draw_boundary(cr, f, a, kOutlineColour, 0.8 * u);
  draw_highlights(cr, f, o.highlight);
  if (o.scale_bar) draw_scale_bar(cr, f);
  draw_colour_bar(cr, f.width, f.height, std::max(f.width, f.height), {vmax, o.label});
}

}  // namespace

int difference_legend_width(int size_px) { return static_cast<int>(std::lround(130 * ui_scale(size_px))); }

RenderInfo render_difference(const Tin& a, const Tin& b, const DifferenceOptions& options, const std::string& path,
                             bool overwrite) {
  image_format_from_path(path);
  const Frame f = difference_frame(a, options);
  RenderInfo info;
  info.size = {f.width + difference_legend_width(std::max(f.width, f.height)), f.height};
  const GridPair z = sample_grids(a, b, pixel_grid(f));
  const double noise = 1e-9 * std::max(height_span(a), height_span(b));
  write_picture(path, overwrite, info.size, [&](cairo_t* cr) { draw_difference(cr, f, a, z.a, z.b, noise, options, info); });
  return info;
}

namespace {

std::string difference_png(const Tin& a, const std::vector<double>& za, const std::vector<double>& zb, double noise,
                           const DifferenceOptions& options, RenderInfo* info) {
  const Frame f = difference_frame(a, options);
  RenderInfo local;
  local.size = {f.width + difference_legend_width(std::max(f.width, f.height)), f.height};
  std::string png = png_picture(local.size, [&](cairo_t* cr) { draw_difference(cr, f, a, za, zb, noise, options, local); });
  if (info) *info = std::move(local);
  return png;
}

}  // namespace

std::string render_difference_png(const Tin& a, const Tin& b, const DifferenceOptions& options, RenderInfo* info) {
  const GridPair z = sample_grids(a, b, pixel_grid(difference_frame(a, options)));
  return difference_png(a, z.a, z.b, 1e-9 * std::max(height_span(a), height_span(b)), options, info);
}

Window most_changed_window(const Tin& a, const Tin& b, double fraction, std::size_t grid_nodes) {
  const Window box = tin_window(a, 0);
  const Grid g = window_grid(box, grid_nodes);
  const GridPair z = sample_grids(a, b, g);
  return changed_window(box, g, z.a, z.b, 1e-9 * std::max(height_span(a), height_span(b)), fraction);
}

DifferenceSamples difference_samples(const Tin& tin, const DifferenceOptions& options, std::size_t grid_nodes) {
  const Grid g = window_grid(tin_window(tin, 0), grid_nodes);
  return {g, sample_grid(tin, g), sample_grid(tin, pixel_grid(difference_frame(tin, options))), height_span(tin)};
}

std::string render_difference_png(const Tin& a, const DifferenceSamples& sa, const DifferenceSamples& sb,
                                  const DifferenceOptions& options, RenderInfo* info) {
  return difference_png(a, sa.pixels, sb.pixels, 1e-9 * std::max(sa.height_span, sb.height_span), options, info);
}

Window most_changed_window(const Tin& a, const DifferenceSamples& sa, const DifferenceSamples& sb, double fraction) {
  return changed_window(tin_window(a, 0), sa.window_grid, sa.window, sb.window,
                        1e-9 * std::max(sa.height_span, sb.height_span), fraction);
}

}  // namespace tinopt
