#include "render/render_cairo.h"

#include <cairo-pdf.h>
#include <cairo-svg.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>

#include "io/atomic_file.h"
#include "core/error.h"

namespace tinopt::render_detail {
namespace {

struct SurfaceDeleter {
  void operator()(cairo_surface_t* s) const { cairo_surface_destroy(s); }
};
struct ContextDeleter {
  void operator()(cairo_t* c) const { cairo_destroy(c); }
};
using Surface = std::unique_ptr<cairo_surface_t, SurfaceDeleter>;
using Context = std::unique_ptr<cairo_t, ContextDeleter>;

void check(cairo_status_t status, const std::string& what) {
  if (status != CAIRO_STATUS_SUCCESS) throw Error(what + ": " + cairo_status_to_string(status));
}

void draw_on(cairo_surface_t* surface, ImageSize size, const DrawFn& draw, const std::string& name) {
  check(cairo_surface_status(surface), name);
  Context cr(cairo_create(surface));
  set_colour(cr.get(), kBackground);
  cairo_rectangle(cr.get(), 0, 0, size.width, size.height);
  cairo_fill(cr.get());
  draw(cr.get());
  check(cairo_status(cr.get()), name);
}

cairo_status_t append_to_string(void* closure, const unsigned char* data, unsigned int length) {
  static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
  return CAIRO_STATUS_SUCCESS;
}

}  // namespace

Frame make_frame(const Window& window, int size_px) {
  const ImageSize s = image_size(window, size_px);
  Frame f;
  f.xmin = window.xmin;
  f.ymax = window.ymax;
  f.scale = std::max(s.width, s.height) / std::max(window.width(), window.height());
  f.width = s.width;
  f.height = s.height;
  return f;
}

double ui_scale(int longest_px) { return std::clamp(longest_px / 1024.0, 0.8, 2.0); }

void write_picture(const std::string& path, bool overwrite, ImageSize size, const DrawFn& draw) {
  const ImageFormat format = image_format_from_path(path);
  AtomicFile file(path, overwrite);
  const std::string& tmp = file.temp_path();
  if (format == ImageFormat::Png) {
    Surface s(cairo_image_surface_create(CAIRO_FORMAT_RGB24, size.width, size.height));
    draw_on(s.get(), size, draw, path);
    check(cairo_surface_write_to_png(s.get(), tmp.c_str()), path + ": cannot write " + kImageFormats[format].words);
  } else {
    Surface s(format == ImageFormat::Svg ? cairo_svg_surface_create(tmp.c_str(), size.width, size.height)
                                         : cairo_pdf_surface_create(tmp.c_str(), size.width, size.height));
    draw_on(s.get(), size, draw, path);
    cairo_surface_finish(s.get());  // flushes the file; errors show in the status
    check(cairo_surface_status(s.get()), path + ": cannot write " + kImageFormats[format].words);
  }
  file.commit();
}

std::string png_picture(ImageSize size, const DrawFn& draw) {
  Surface s(cairo_image_surface_create(CAIRO_FORMAT_RGB24, size.width, size.height));
  draw_on(s.get(), size, draw, "PNG in memory");
  std::string bytes;
  check(cairo_surface_write_to_png_stream(s.get(), append_to_string, &bytes), "PNG in memory");
  return bytes;
}

void Raster::paint(cairo_t* cr, double x, double y) const {
  Surface s(cairo_image_surface_create(CAIRO_FORMAT_ARGB32, width, height));
  check(cairo_surface_status(s.get()), "raster layer");
  cairo_surface_flush(s.get());
  unsigned char* data = cairo_image_surface_get_data(s.get());
  const int stride = cairo_image_surface_get_stride(s.get());
  for (int j = 0; j < height; ++j)
    std::copy_n(pixels.data() + static_cast<std::size_t>(j) * width, width,
                reinterpret_cast<std::uint32_t*>(data + static_cast<std::ptrdiff_t>(j) * stride));
  cairo_surface_mark_dirty(s.get());
  cairo_save(cr);
  cairo_set_source_surface(cr, s.get(), x, y);
  cairo_pattern_set_filter(cairo_get_source(cr), CAIRO_FILTER_NEAREST);
  cairo_paint(cr);
  cairo_restore(cr);
}

TriangleSet triangles_meeting(const Tin& tin, const Window& w) {
  enum : std::uint8_t { kLeft = 1, kRight = 2, kBelow = 4, kAbove = 8 };
  std::vector<std::uint8_t> side(tin.vertices.size());
  bool any_outside = false;
  for (std::size_t v = 0; v < side.size(); ++v) {
    const Vec3& p = tin.vertices[v];
    side[v] = static_cast<std::uint8_t>((p.x < w.xmin ? kLeft : 0) | (p.x > w.xmax ? kRight : 0) |
                                        (p.y < w.ymin ? kBelow : 0) | (p.y > w.ymax ? kAbove : 0));
    any_outside |= side[v] != 0;
  }
  TriangleSet set;
  if (!any_outside) return set;
  set.all = false;
  // All three corners beyond the same side of w: exactly when the bounding box misses it.
  for (std::size_t t = 0; t < tin.triangles.size(); ++t) {
    const Triangle& tri = tin.triangles[t];
    if ((side[tri[0]] & side[tri[1]] & side[tri[2]]) == 0) set.some.push_back(static_cast<Index>(t));
  }
  return set;
}

std::vector<Index> triangle_ids(const Tin& tin, const Frame& f, const TriangleSet& set) {
  std::vector<Index> ids(static_cast<std::size_t>(f.width) * f.height, kNone);
  set.for_each(tin, [&](Index t) {
    const Triangle& tri = tin.triangles[t];
    const Vec3 &a = tin.vertices[tri[0]], &b = tin.vertices[tri[1]], &c = tin.vertices[tri[2]];
    // Pixel-space corners; pixel centres are at integer + 0.5.
    const double ax = f.px(a.x), ay = f.py(a.y), bx = f.px(b.x) - ax, by = f.py(b.y) - ay;
    const double cx = f.px(c.x) - ax, cy = f.py(c.y) - ay;
    const double det = bx * cy - by * cx;
    if (det == 0) return;
    const double lo_x = std::min({0.0, bx, cx}) + ax, hi_x = std::max({0.0, bx, cx}) + ax;
    const double lo_y = std::min({0.0, by, cy}) + ay, hi_y = std::max({0.0, by, cy}) + ay;
    const long i0 = std::max(0L, static_cast<long>(std::ceil(lo_x - 0.5)));
    const long i1 = std::min(static_cast<long>(f.width) - 1, static_cast<long>(std::floor(hi_x - 0.5)));
    const long j0 = std::max(0L, static_cast<long>(std::ceil(lo_y - 0.5)));
    const long j1 = std::min(static_cast<long>(f.height) - 1, static_cast<long>(std::floor(hi_y - 0.5)));
    if (i0 > i1 || j0 > j1) return;
    const double eps = 1e-9;  // pixel centres exactly on an edge are not lost between triangles
    for (long j = j0; j <= j1; ++j) {
      const double py = static_cast<double>(j) + 0.5 - ay;
      for (long i = i0; i <= i1; ++i) {
        const double px = static_cast<double>(i) + 0.5 - ax;
        const double u = (px * cy - py * cx) / det, v = (bx * py - by * px) / det;
        if (u < -eps || v < -eps || u + v > 1 + eps) continue;
        ids[static_cast<std::size_t>(j) * f.width + static_cast<std::size_t>(i)] = t;
      }
    }
  });
  return ids;
}

void set_colour(cairo_t* cr, const Rgb& c, double alpha) { cairo_set_source_rgba(cr, c.r, c.g, c.b, alpha); }

double draw_text(cairo_t* cr, double x, double y, const std::string& text, double size, Align align,
                 const Rgb& colour) {
  cairo_select_font_face(cr, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, size);
  cairo_text_extents_t e;
  cairo_text_extents(cr, text.c_str(), &e);
  const double x0 = align == Align::Left ? x : align == Align::Centre ? x - e.x_advance / 2 : x - e.x_advance;
  set_colour(cr, colour);
  cairo_move_to(cr, x0, y);
  cairo_show_text(cr, text.c_str());
  return e.x_advance;
}

double nice_floor(double v) {
  const double p = std::pow(10.0, std::floor(std::log10(v)));
  const double m = v / p;
  return (m >= 5 ? 5 : m >= 2 ? 2 : 1) * p;
}

std::string format_number(double v) {
  char buf[40];
  if (v == std::round(v) && std::abs(v) >= 1e4 && std::abs(v) < 1e15) {
    std::snprintf(buf, sizeof buf, "%.0f", std::abs(v));
    std::string digits = buf, out = v < 0 ? "-" : "";
    for (std::size_t k = 0; k < digits.size(); ++k) {
      if (k > 0 && (digits.size() - k) % 3 == 0) out += "\u2009";
      out += digits[k];
    }
    return out;
  }
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

void draw_scale_bar(cairo_t* cr, const Frame& f) {
  const double u = ui_scale(std::max(f.width, f.height));
  const double length = nice_floor(0.2 * f.width / f.scale);  // metres
  const double w = length * f.scale, h = 5 * u, x = 14 * u, y = f.height - 14 * u;
  if (w < 8 || f.height < 40 * u) return;
  // A white box under the bar keeps it legible over dark shading.
  set_colour(cr, kBackground, 0.8);
  cairo_rectangle(cr, x - 6 * u, y - h - 20 * u, w + 12 * u, h + 26 * u);
  cairo_fill(cr);
  // Alternating black and white halves, outlined.
  set_colour(cr, kTextColour);
  cairo_rectangle(cr, x, y - h, w / 2, h);
  cairo_fill(cr);
  cairo_set_line_width(cr, 1 * u);
  cairo_rectangle(cr, x, y - h, w, h);
  cairo_stroke(cr);
  draw_text(cr, x, y - h - 5 * u, "0", 11 * u, Align::Centre);
  draw_text(cr, x + w, y - h - 5 * u, format_number(length) + " m", 11 * u, Align::Centre);
}

void draw_highlights(cairo_t* cr, const Frame& f, const std::vector<Window>& windows) {
  const double u = ui_scale(std::max(f.width, f.height));
  for (const Window& w : windows) {
    if (w.empty()) continue;
    cairo_rectangle(cr, f.px(w.xmin), f.py(w.ymax), w.width() * f.scale, w.height() * f.scale);
    set_colour(cr, kBackground, 0.9);
    cairo_set_line_width(cr, 4 * u);
    cairo_stroke_preserve(cr);
    set_colour(cr, kHighlightColour);
    cairo_set_line_width(cr, 2 * u);
    cairo_stroke(cr);
  }
}

void draw_boundary(cairo_t* cr, const Frame& f, const Tin& tin, const Rgb& colour, double width) {
  set_colour(cr, colour);
  cairo_set_line_width(cr, width);
  // Stroked in batches, as the wireframe is: Cairo's stroker holds about 2 KB per round-capped edge of one
  // path, 66 MB a picture for the 30 000 shore edges of 6 000 ponds.
  std::size_t in_path = 0;
  for (std::size_t t = 0; t < tin.triangles.size(); ++t)
    for (Index i = 0; i < 3; ++i)
      if (tin.neighbours[t][i] == kNone) {
        const Vec3& p = tin.vertices[tin.triangles[t][next3(i)]];
        const Vec3& q = tin.vertices[tin.triangles[t][prev3(i)]];
        cairo_move_to(cr, f.px(p.x), f.py(p.y));
        cairo_line_to(cr, f.px(q.x), f.py(q.y));
        if (++in_path == 2000) cairo_stroke(cr), in_path = 0;
      }
  cairo_stroke(cr);
}

}  // namespace tinopt::render_detail
