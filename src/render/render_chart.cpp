// The dihedral-angle histogram chart: two bar series over the same bins, axes, labels and a legend.
#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "render/render.h"
#include "render/render_cairo.h"

namespace tinopt {
namespace {

using namespace render_detail;

const Rgb kSeriesA = hex(0x8c9bb0), kSeriesB = hex(0xd9672b);
const Rgb kGridColour = hex(0xe2e2e2);

std::string bin_label(double lo, double hi) { return format_number(lo) + "\u2013" + format_number(hi); }

void draw_chart(cairo_t* cr, ImageSize size, const DihedralHistogram& a, const DihedralHistogram& b,
                const ChartOptions& o) {
  const double u = ui_scale(std::max(size.width, size.height) * 1024 / 900);
  const double left = 78 * u, right = size.width - 20 * u, top = 66 * u, bottom = size.height - 64 * u;
  if (right - left < 20 || bottom - top < 20) return;
  const std::size_t n = a.counts.size();
  std::size_t cmax = 1;
  for (std::size_t k = 0; k < n; ++k) cmax = std::max({cmax, a.counts[k], b.counts[k]});

  // Vertical scale: log from 0.5 (so a count of 1 still shows) to the next power of ten, or linear.
  const double lo = o.log_scale ? std::log10(0.5) : 0;
  const double hi = o.log_scale ? std::ceil(std::log10(static_cast<double>(cmax)) + 1e-9)
                                : static_cast<double>(cmax) * 1.08;
  auto y_of = [&](double count) {
    const double v = o.log_scale ? std::log10(std::max(count, 0.5)) : count;
    return bottom - (bottom - top) * (v - lo) / (hi - lo);
  };

  // Grid lines and y tick labels.
  const double font = 11 * u;
  cairo_set_line_width(cr, 1 * u);
  std::vector<double> ticks;
  if (o.log_scale) {
    for (int e = 0; e <= static_cast<int>(hi); ++e) ticks.push_back(std::pow(10.0, e));
  } else {
    const double step = nice_floor(hi / 5);
    for (double v = 0; v <= hi; v += step) ticks.push_back(v);
  }
  for (double v : ticks) {
    const double y = y_of(v);
    set_colour(cr, kGridColour);
    cairo_move_to(cr, left, y);
    cairo_line_to(cr, right, y);
    cairo_stroke(cr);
    draw_text(cr, left - 6 * u, y + font * 0.35, format_number(v), font, Align::Right);
  }

  // Bars: two per bin, centred in the bin's slot.
  const double slot = (right - left) / static_cast<double>(n);
  const double bar = slot * 0.36;
  for (std::size_t k = 0; k < n; ++k) {
    const double x = left + slot * static_cast<double>(k) + slot / 2;
    for (int s = 0; s < 2; ++s) {
      const std::size_t c = (s == 0 ? a : b).counts[k];
      if (c == 0) continue;
      const double x0 = s == 0 ? x - bar : x, y = y_of(static_cast<double>(c));
      set_colour(cr, s == 0 ? kSeriesA : kSeriesB);
      cairo_rectangle(cr, x0, y, bar, bottom - y);
      cairo_fill(cr);
      if (bar >= 18 * u) draw_text(cr, x0 + bar / 2, y - 3 * u, std::to_string(c), 9 * u, Align::Centre);
    }
    draw_text(cr, x, bottom + 16 * u, bin_label(a.edges_deg[k], a.edges_deg[k + 1]), font, Align::Centre);
  }

  // Axes, titles, legend.
  set_colour(cr, kTextColour);
  cairo_move_to(cr, left, top - 6 * u);
  cairo_line_to(cr, left, bottom);
  cairo_line_to(cr, right, bottom);
  cairo_stroke(cr);
  draw_text(cr, (left + right) / 2, bottom + 40 * u, "dihedral angle (degrees)", 12 * u, Align::Centre);
  cairo_save(cr);
  cairo_translate(cr, 20 * u, (top + bottom) / 2);
  cairo_rotate(cr, -std::acos(-1.0) / 2);
  draw_text(cr, 0, 0, o.log_scale ? "interior edges (log scale)" : "interior edges", 12 * u, Align::Centre);
  cairo_restore(cr);
  cairo_select_font_face(cr, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_BOLD);
  cairo_set_font_size(cr, 15 * u);
  set_colour(cr, kTextColour);
  cairo_move_to(cr, left, 24 * u);
  cairo_show_text(cr, o.title.c_str());
  double lx = left;
  for (int s = 0; s < 2; ++s) {
    const DihedralHistogram& h = s == 0 ? a : b;
    set_colour(cr, s == 0 ? kSeriesA : kSeriesB);
    cairo_rectangle(cr, lx, 36 * u, 12 * u, 12 * u);
    cairo_fill(cr);
    const std::string text = (s == 0 ? o.label_a : o.label_b) + "  (max " + format_number(h.max_deg) + "\u00b0)";
    lx += 18 * u + draw_text(cr, lx + 18 * u, 46 * u, text, font) + 24 * u;
  }
}

void check_bins(const DihedralHistogram& a, const DihedralHistogram& b) {
  if (a.edges_deg != b.edges_deg || a.counts.size() != b.counts.size() || a.counts.size() + 1 != a.edges_deg.size() ||
      a.counts.empty())
    throw Error("histogram chart: the two dihedral histograms have different or no bins");
}

}  // namespace

RenderInfo render_histogram_chart(const DihedralHistogram& a, const DihedralHistogram& b, const ChartOptions& options,
                                  const std::string& path, bool overwrite) {
  image_format_from_path(path);
  check_bins(a, b);
  RenderInfo info;
  info.size = {std::max(1, options.width), std::max(1, options.height)};
  write_picture(path, overwrite, info.size, [&](cairo_t* cr) { draw_chart(cr, info.size, a, b, options); });
  return info;
}

std::string render_histogram_chart_png(const DihedralHistogram& a, const DihedralHistogram& b,
                                       const ChartOptions& options) {
  check_bins(a, b);
  const ImageSize size{std::max(1, options.width), std::max(1, options.height)};
  return png_picture(size, [&](cairo_t* cr) { draw_chart(cr, size, a, b, options); });
}

}  // namespace tinopt
