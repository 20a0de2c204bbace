// render_map: hillshade and tint rasterised per pixel (triangle id buffer, flat shading per triangle),
// then wireframe and contours as Cairo vectors.
#include <algorithm>
#include <cmath>
#include <numbers>

#include "render/render.h"
#include "render/render_cairo.h"
#include "core/tin_sample.h"

namespace tinopt {
namespace {

using namespace render_detail;

constexpr double kDeg = std::numbers::pi / 180;

// Per triangle: the plane z = z0 + gx (x - x0) + gy (y - y0) through its first corner.
struct Plane {
  double gx = 0, gy = 0;
  bool ok = false;
};
Plane plane_of(const Tin& tin, const Triangle& tri) {
  const Vec3 &a = tin.vertices[tri[0]], &b = tin.vertices[tri[1]], &c = tin.vertices[tri[2]];
  const Vec3 n = cross(b - a, c - a);
  if (n.z == 0) return {};
  return {-n.x / n.z, -n.y / n.z, true};
}

// GDAL's hillshade of a plane: cos of the angle between its upward normal and the light, clamped at 0.
double shade(const Plane& p, double z_factor, const Vec3& light) {
  if (!p.ok) return light.z;  // a vertical sliver: shade as flat ground
  const Vec3 n{-p.gx * z_factor, -p.gy * z_factor, 1};
  return std::max(0.0, dot(n, light) / norm(n));
}

// Grey of a shade value: a little lifted so that slopes facing away stay readable on a light page.
Rgb grey(double s) {
  const double v = 0.16 + 0.84 * s;
  return {v, v, v};
}

// Per pixel (rows from the top): z of the surface at the pixel centre (NaN outside the TIN) and its shade.
struct PixelSurface {
  std::vector<float> z, shade;
};

// Exact flat shading: each pixel takes the shade of the triangle under its centre.
PixelSurface flat_shaded(const Tin& tin, const Frame& f, const TriangleSet& near, const MapOptions& o,
                         const Vec3& light) {
  const std::vector<Index> ids = triangle_ids(tin, f, near);
  PixelSurface ps{std::vector<float>(ids.size(), NAN), std::vector<float>(ids.size(), 0.0f)};
  // Planes of the triangles the pixels show, not of the whole TIN: a zoomed view shows a few of millions.
  Index last = kNone;
  Plane plane;
  float last_shade = 0;
  for (int j = 0; j < f.height; ++j)
    for (int i = 0; i < f.width; ++i) {
      const std::size_t k = static_cast<std::size_t>(j) * f.width + i;
      const Index t = ids[k];
      if (t == kNone) continue;
      if (t != last) {
        last = t;
        plane = plane_of(tin, tin.triangles[t]);
        last_shade = static_cast<float>(shade(plane, o.z_factor, light));
      }
      const Vec3& a = tin.vertices[tin.triangles[t][0]];
      const double dx = f.wx(i + 0.5) - a.x, dy = f.wy(j + 0.5) - a.y;
      ps.z[k] = static_cast<float>(a.z + (plane.ok ? plane.gx * dx + plane.gy * dy : 0));
      ps.shade[k] = last_shade;
    }
  return ps;
}

// Triangles smaller than pixels would alias into speckle: shade the surface as sampled at the pixel
// centres instead, gradient by central differences (one-sided at the TIN's edge), like a DEM hillshade.
PixelSurface grid_shaded(const Tin& tin, const Frame& f, const TriangleSet& near, const MapOptions& o,
                         const Vec3& light) {
  const std::size_t w = static_cast<std::size_t>(f.width), h = static_cast<std::size_t>(f.height);
  Grid g;  // the pixel centres plus a one-pixel border; rows go up from the bottom border
  g.dx = g.dy = 1 / f.scale;
  g.x0 = f.wx(-0.5);
  g.y0 = f.wy(f.height + 0.5);
  g.nx = w + 2;
  g.ny = h + 2;
  const std::vector<double> z = near.all ? sample_grid(tin, g) : sample_grid(tin, g, near.some);
  auto at = [&](std::size_t c, std::size_t r) { return z[r * g.nx + c]; };
  // Derivative from the two neighbours, or one of them and the centre.
  auto slope = [](double lo, double mid, double hi, double step) {
    if (!std::isnan(lo) && !std::isnan(hi)) return (hi - lo) / (2 * step);
    if (!std::isnan(hi)) return (hi - mid) / step;
    if (!std::isnan(lo)) return (mid - lo) / step;
    return 0.0;
  };
  PixelSurface ps{std::vector<float>(w * h, NAN), std::vector<float>(w * h, 0.0f)};
  for (std::size_t j = 0; j < h; ++j)
    for (std::size_t i = 0; i < w; ++i) {
      const std::size_t c = i + 1, r = h - j;  // grid node of pixel (i, j)
      const double zc = at(c, r);
      if (std::isnan(zc)) continue;
      Plane p;
      p.gx = slope(at(c - 1, r), zc, at(c + 1, r), g.dx);
      p.gy = slope(at(c, r - 1), zc, at(c, r + 1), g.dy);
      p.ok = true;
      ps.z[j * w + i] = static_cast<float>(zc);
      ps.shade[j * w + i] = static_cast<float>(shade(p, o.z_factor, light));
    }
  return ps;
}

// Whether every vertex lies in w (edges included): then so does every triangle and every edge, and the
// layers can count them without reading their corners (three random reads a triangle on a large TIN).
bool holds_every_vertex(const Tin& tin, const Window& w) {
  return std::all_of(tin.vertices.begin(), tin.vertices.end(),
                     [&](const Vec3& p) { return p.x >= w.xmin && p.x <= w.xmax && p.y >= w.ymin && p.y <= w.ymax; });
}

// More triangles than a quarter of the pixels in the window: the triangles are smaller than 2 x 2 pixels.
// `inside`: holds_every_vertex(tin, f.window()).
bool dense(const Tin& tin, const Frame& f, const TriangleSet& near, bool inside) {
  const Window w = f.window();
  std::size_t n = inside ? tin.triangles.size() : 0;
  if (!inside) near.for_each(tin, [&](Index i) {
    const Triangle& t = tin.triangles[i];
    const Vec3 &a = tin.vertices[t[0]], &b = tin.vertices[t[1]], &c = tin.vertices[t[2]];
    n += std::max({a.x, b.x, c.x}) >= w.xmin && std::min({a.x, b.x, c.x}) <= w.xmax &&
         std::max({a.y, b.y, c.y}) >= w.ymin && std::min({a.y, b.y, c.y}) <= w.ymax;
  });
  return static_cast<double>(n) > 0.25 * f.width * f.height;
}

void draw_surface(cairo_t* cr, const Frame& f, const Tin& tin, const TriangleSet& near, bool inside,
                  const MapOptions& o) {
  const Vec3 light{std::cos(o.altitude_deg * kDeg) * std::sin(o.azimuth_deg * kDeg),
                   std::cos(o.altitude_deg * kDeg) * std::cos(o.azimuth_deg * kDeg), std::sin(o.altitude_deg * kDeg)};
  const PixelSurface ps =
      dense(tin, f, near, inside) ? grid_shaded(tin, f, near, o, light) : flat_shaded(tin, f, near, o, light);
  const auto [zmin, zmax] = height_range(tin);
  const double zrange = zmax > zmin ? zmax - zmin : 1;
  const double flat = light.z;  // shade of level ground

  Raster r(f.width, f.height);
  for (std::size_t k = 0; k < ps.z.size(); ++k) {
    if (std::isnan(ps.z[k])) continue;
    const double s = ps.shade[k];
    Rgb c;
    if (o.tint) {
      c = elevation_colour((ps.z[k] - zmin) / zrange);
      if (o.hillshade) {
        // Level ground keeps its tint; slopes darken towards the shadow and lighten towards the light.
        const double m = std::clamp(0.35 + 0.65 * s / flat, 0.0, 1.25);
        c = {std::min(1.0, c.r * m), std::min(1.0, c.g * m), std::min(1.0, c.b * m)};
      }
    } else {
      c = grey(s);
    }
    r.pixels[k] = to_pixel(c);
  }
  r.paint(cr);
}

bool overlaps(const Window& w, double x0, double y0, double x1, double y1) {
  return std::max(x0, x1) >= w.xmin && std::min(x0, x1) <= w.xmax && std::max(y0, y1) >= w.ymin &&
         std::min(y0, y1) <= w.ymax;
}

// Calls f(p, q) once for every edge of the set's triangles (interior edges from their lower-numbered
// triangle, whether or not the other one is in the set: the same edges in the same order as from all).
template <class F>
void for_each_edge(const Tin& tin, const TriangleSet& set, F&& f) {
  const bool have_neighbours = tin.neighbours.size() == tin.triangles.size();
  set.for_each(tin, [&](Index t) {
    for (Index i = 0; i < 3; ++i) {
      const Index n = have_neighbours ? tin.neighbours[t][i] : kNone;
      if (n == kNone || n > t) f(tin.vertices[tin.triangles[t][next3(i)]], tin.vertices[tin.triangles[t][prev3(i)]]);
    }
  });
}

void draw_wireframe(cairo_t* cr, const Frame& f, const Tin& tin, const TriangleSet& near, bool inside,
                    const MapOptions& o, RenderInfo& info) {
  const Window w = f.window();
  std::size_t visible = 0;
  double length_px = 0;  // needed only for a wireframe that is drawn: at most max_edges edges
  if (inside) {  // every edge is in the window: count them from the neighbour table
    const bool have_neighbours = tin.neighbours.size() == tin.triangles.size();
    for (std::size_t t = 0; t < tin.triangles.size(); ++t)
      for (Index i = 0; i < 3; ++i) {
        const Index n = have_neighbours ? tin.neighbours[t][i] : kNone;
        visible += n == kNone || n > static_cast<Index>(t);
      }
  }
  if (!inside || visible <= o.max_edges) {
    visible = 0;
    for_each_edge(tin, near, [&](const Vec3& p, const Vec3& q) {
      if (!overlaps(w, p.x, p.y, q.x, q.y)) return;
      if (++visible <= o.max_edges) length_px += std::hypot(q.x - p.x, q.y - p.y) * f.scale;
    });
  }
  if (visible > o.max_edges) {
    info.wireframe_skipped = true;
    info.warnings.push_back("wireframe skipped: " + std::to_string(visible) + " edges in the window (more than " +
                            std::to_string(o.max_edges) + "); choose a smaller --window");
    return;
  }
  if (visible == 0) return;
  // Thin lines where the edges are short, so dense meshes stay a texture rather than a black mass.
  const double mean = length_px / static_cast<double>(visible);
  const double width = std::clamp(mean / 25, 0.3, 1.0) * ui_scale(std::max(f.width, f.height));
  const double alpha = std::clamp(mean / 8, 0.45, 0.9);
  cairo_save(cr);
  cairo_set_line_width(cr, width);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
  set_colour(cr, kWireColour, alpha);
  std::size_t in_path = 0;
  for_each_edge(tin, near, [&](const Vec3& p, const Vec3& q) {
    if (!overlaps(w, p.x, p.y, q.x, q.y)) return;
    cairo_move_to(cr, f.px(p.x), f.py(p.y));
    cairo_line_to(cr, f.px(q.x), f.py(q.y));
    // Stroke in batches: one huge path costs Cairo more memory than time saved.
    if (++in_path == 20000) cairo_stroke(cr), in_path = 0;
  });
  cairo_stroke(cr);
  cairo_restore(cr);
  info.edges_drawn = visible;
}

bool is_index(const ContourLine& c, double index_interval) {
  if (index_interval > 0) {
    const double q = c.level / index_interval;
    return std::abs(q - std::round(q)) < 1e-6;
  }
  return c.level_index % 5 == 0;
}

void draw_contours(cairo_t* cr, const Frame& f, const std::vector<ContourLine>& lines, const MapOptions& o,
                   RenderInfo& info) {
  const Window w = f.window();
  const double u = ui_scale(std::max(f.width, f.height));
  cairo_save(cr);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
  set_colour(cr, kContourColour);
  for (const bool index : {false, true}) {
    cairo_set_line_width(cr, index ? 1.5 * u : 0.7 * u);
    std::size_t in_path = 0;
    for (const ContourLine& c : lines) {
      if (c.points.size() < 2 || is_index(c, o.index_interval) != index) continue;
      double x0 = c.points[0].x, x1 = x0, y0 = c.points[0].y, y1 = y0;
      for (const Vec3& p : c.points) x0 = std::min(x0, p.x), x1 = std::max(x1, p.x), y0 = std::min(y0, p.y), y1 = std::max(y1, p.y);
      if (!overlaps(w, x0, y0, x1, y1)) continue;
      ++info.contour_lines;
      cairo_move_to(cr, f.px(c.points[0].x), f.py(c.points[0].y));
      for (std::size_t k = 1; k < c.points.size(); ++k) cairo_line_to(cr, f.px(c.points[k].x), f.py(c.points[k].y));
      if (c.closed) cairo_close_path(cr);
      in_path += c.points.size();
      if (in_path > 50000) cairo_stroke(cr), in_path = 0;
    }
    cairo_stroke(cr);
  }
  cairo_restore(cr);
}

void draw_constraints(cairo_t* cr, const Frame& f, const Tin& tin, const MapOptions& o) {
  const double u = ui_scale(std::max(f.width, f.height));
  cairo_save(cr);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
  if (o.boundary && tin.neighbours.size() == tin.triangles.size()) draw_boundary(cr, f, tin, kBoundaryColour, 1.6 * u);
  set_colour(cr, kBreaklineColour);
  cairo_set_line_width(cr, 1.6 * u);
  for (const std::vector<Vec3>& line : o.breaklines) {
    if (line.size() < 2) continue;
    cairo_move_to(cr, f.px(line[0].x), f.py(line[0].y));
    for (std::size_t k = 1; k < line.size(); ++k) cairo_line_to(cr, f.px(line[k].x), f.py(line[k].y));
    cairo_stroke(cr);
  }
  cairo_restore(cr);
}

void draw_map(cairo_t* cr, const Frame& f, const Tin& tin, const std::vector<ContourLine>& contours,
              const MapOptions& o, RenderInfo& info) {
  const bool surface = (o.hillshade || o.tint) && !tin.triangles.empty();
  // Every triangle that can reach a pixel of the surface (whose grid has a one-pixel border) or an edge
  // of the window: the layers scan these only.
  const Window w = f.window();
  const double border = 2 / f.scale;
  const TriangleSet near = surface || o.wireframe
                               ? triangles_meeting(tin, {w.xmin - border, w.ymin - border, w.xmax + border, w.ymax + border})
                               : TriangleSet{};
  const bool inside = (surface || o.wireframe) && near.all && holds_every_vertex(tin, w);
  if (surface) draw_surface(cr, f, tin, near, inside, o);
  if (o.wireframe) draw_wireframe(cr, f, tin, near, inside, o, info);
  if (!contours.empty()) draw_contours(cr, f, contours, o, info);
  if (o.boundary || !o.breaklines.empty()) draw_constraints(cr, f, tin, o);
  draw_highlights(cr, f, o.highlight);
  if (o.scale_bar) draw_scale_bar(cr, f);
}

Frame map_frame(const Tin& tin, const MapOptions& o) {
  return make_frame(o.window.empty() ? tin_window(tin) : o.window, o.size_px);
}

}  // namespace

RenderInfo render_map(const Tin& tin, const std::vector<ContourLine>& contours, const MapOptions& options,
                      const std::string& path, bool overwrite) {
  image_format_from_path(path);  // a bad extension fails before any drawing
  const Frame f = map_frame(tin, options);
  RenderInfo info;
  info.size = {f.width, f.height};
  write_picture(path, overwrite, info.size, [&](cairo_t* cr) { draw_map(cr, f, tin, contours, options, info); });
  return info;
}

std::string render_map_png(const Tin& tin, const std::vector<ContourLine>& contours, const MapOptions& options,
                           RenderInfo* info) {
  const Frame f = map_frame(tin, options);
  RenderInfo local;
  local.size = {f.width, f.height};
  std::string png = png_picture(local.size, [&](cairo_t* cr) { draw_map(cr, f, tin, contours, options, local); });
  if (info) *info = std::move(local);
  return png;
}

}  // namespace tinopt
