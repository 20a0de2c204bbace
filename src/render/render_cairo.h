// What the drawing code shares inside the library (not part of the public API: it exposes Cairo):
// the world-to-pixel frame, output to a file or to PNG bytes, text, scale bar and outline helpers.
#pragma once
#include <cairo.h>

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "render/colormap.h"
#include "render/render.h"

namespace tinopt::render_detail {

// World to pixel: px = (x - xmin) * scale, py = (ymax - y) * scale; the image is width x height pixels.
struct Frame {
  double xmin = 0, ymax = 0, scale = 1;
  int width = 0, height = 0;
  double px(double x) const { return (x - xmin) * scale; }
  double py(double y) const { return (ymax - y) * scale; }
  double wx(double px) const { return xmin + px / scale; }  // world x of pixel coordinate px
  double wy(double py) const { return ymax - py / scale; }
  Window window() const { return {xmin, ymax - height / scale, xmin + width / scale, ymax}; }
};
Frame make_frame(const Window& window, int size_px);

// Line widths and text sizes scale with the picture: 1 at 1024 px, within [0.8, 2] (text stays legible).
double ui_scale(int longest_px);

using DrawFn = std::function<void(cairo_t*)>;

// Draws on a fresh surface of the format the extension names (background already filled) and writes it
// atomically; throws Error naming the path when Cairo fails.
void write_picture(const std::string& path, bool overwrite, ImageSize size, const DrawFn& draw);
// The same drawn on an image surface, as PNG bytes.
std::string png_picture(ImageSize size, const DrawFn& draw);

// A premultiplied-ARGB pixel buffer the size of the frame, transparent until written; paint() puts it on
// the context at (x, y).
struct Raster {
  int width = 0, height = 0;
  std::vector<std::uint32_t> pixels;  // row by row from the top
  Raster(int w, int h) : width(w), height(h), pixels(static_cast<std::size_t>(w) * h, 0u) {}
  void paint(cairo_t* cr, double x = 0, double y = 0) const;
};

// Some of a TIN's triangles, in increasing order, or all of them.
struct TriangleSet {
  bool all = true;
  std::vector<Index> some;  // when !all
  template <class F>
  void for_each(const Tin& tin, F&& f) const {
    if (!all) {
      for (const Index t : some) f(t);
      return;
    }
    for (std::size_t t = 0; t < tin.triangles.size(); ++t) f(static_cast<Index>(t));
  }
};

// The triangles whose XY bounding box meets `w`; all of them when w holds every vertex. A zoomed view then
// scans a few of millions: one pass over the vertices (which side of w each lies beyond, one byte) and
// one over the triangles with those bytes instead of three random vertex reads.
TriangleSet triangles_meeting(const Tin& tin, const Window& w);

// Triangle index of every pixel centre of the frame (kNone where no triangle covers it), by scan
// conversion of each triangle over the pixels its bounding box covers; only the triangles of `set`,
// which must hold every triangle that covers a pixel centre.
std::vector<Index> triangle_ids(const Tin& tin, const Frame& f, const TriangleSet& set = {});

void set_colour(cairo_t* cr, const Rgb& c, double alpha = 1);
enum class Align { Left, Centre, Right };
// Text with its baseline at y; returns its advance width.
double draw_text(cairo_t* cr, double x, double y, const std::string& text, double size, Align align = Align::Left,
                 const Rgb& colour = kTextColour);
// A round number (1, 2 or 5 x 10^k) close to and not above v > 0.
double nice_floor(double v);
// Formats a value for an axis or bar label: no trailing zeros, at most 4 significant digits; whole
// numbers up to 10^15 in full with thin spaces between thousands (10 000, not 1e+04).
std::string format_number(double v);

// Scale bar at the bottom left: about a fifth of the width, a round length in metres.
void draw_scale_bar(cairo_t* cr, const Frame& f);
// Red outlines of the windows.
void draw_highlights(cairo_t* cr, const Frame& f, const std::vector<Window>& windows);
// The TIN's boundary edges as a thin line.
void draw_boundary(cairo_t* cr, const Frame& f, const Tin& tin, const Rgb& colour, double width);

}  // namespace tinopt::render_detail
