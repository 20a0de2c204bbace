// The renderer: image sizes and headers, layers drawn where the geometry says, the difference map, the
// zoom window, the histogram chart, and `tinopt render`.
#include <gtest/gtest.h>

#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "render/colormap.h"
#include "triangulate/delaunay.h"
#include "core/error.h"
#include "mesh_fixtures.h"
#include "render/render.h"
#include "core/tin_sample.h"
#include "core/tin_diff.h"
#include "render/render_cairo.h"
#include "test_util.h"
#include "core/tin_stats.h"

namespace tinopt {
namespace {

// Cairo keeps font caches for the process; freeing them at exit keeps LeakSanitizer quiet.
struct CairoCleanup : ::testing::Environment {
  void TearDown() override { cairo_debug_reset_static_data(); }
};
[[maybe_unused]] const auto* const kCairoCleanup = ::testing::AddGlobalTestEnvironment(new CairoCleanup);

// A decoded PNG: 8-bit channels per pixel.
struct Image {
  int width = 0, height = 0;
  std::vector<std::uint32_t> px;  // xRGB
  Rgb at(int i, int j) const {
    const std::uint32_t v = px[static_cast<std::size_t>(j) * width + i];
    return {((v >> 16) & 255) / 255.0, ((v >> 8) & 255) / 255.0, (v & 255) / 255.0};
  }
};

Image from_surface(cairo_surface_t* s) {
  Image im;
  EXPECT_EQ(cairo_surface_status(s), CAIRO_STATUS_SUCCESS);
  if (cairo_surface_status(s) != CAIRO_STATUS_SUCCESS) return im;
  cairo_surface_flush(s);
  im.width = cairo_image_surface_get_width(s);
  im.height = cairo_image_surface_get_height(s);
  const int stride = cairo_image_surface_get_stride(s);
  const unsigned char* data = cairo_image_surface_get_data(s);
  for (int j = 0; j < im.height; ++j)
    for (int i = 0; i < im.width; ++i)
      im.px.push_back(reinterpret_cast<const std::uint32_t*>(data + static_cast<std::ptrdiff_t>(j) * stride)[i]);
  cairo_surface_destroy(s);
  return im;
}

Image read_png_file(const std::string& path) { return from_surface(cairo_image_surface_create_from_png(path.c_str())); }

Image decode_png(const std::string& bytes) {
  struct Reader {
    const std::string* s;
    std::size_t pos = 0;
  } r{&bytes};
  auto read = [](void* closure, unsigned char* data, unsigned int length) {
    auto* rd = static_cast<Reader*>(closure);
    if (rd->pos + length > rd->s->size()) return CAIRO_STATUS_READ_ERROR;
    std::copy_n(rd->s->data() + rd->pos, length, data);
    rd->pos += length;
    return CAIRO_STATUS_SUCCESS;
  };
  return from_surface(cairo_image_surface_create_from_png_stream(read, &r));
}

// Channels within 1/255 (8-bit rounding).
bool same_colour(const Rgb& a, const Rgb& b) {
  return std::abs(a.r - b.r) <= 1.01 / 255 && std::abs(a.g - b.g) <= 1.01 / 255 && std::abs(a.b - b.b) <= 1.01 / 255;
}
double luminance(const Rgb& c) { return 0.2126 * c.r + 0.7152 * c.g + 0.0722 * c.b; }

double non_background_fraction(const Image& im, int width) {
  std::size_t n = 0;
  for (int j = 0; j < im.height; ++j)
    for (int i = 0; i < width; ++i) n += !same_colour(im.at(i, j), kBackground);
  return static_cast<double>(n) / (static_cast<double>(width) * im.height);
}

// Fraction of all pixels that are not grey (channels more than 0.05 apart), and of those where green leads.
struct Colouring {
  double coloured = 0, green = 0;
};
Colouring colouring(const Image& im) {
  std::size_t coloured = 0, green = 0;
  for (int j = 0; j < im.height; ++j)
    for (int i = 0; i < im.width; ++i) {
      const Rgb c = im.at(i, j);
      coloured += std::max({c.r, c.g, c.b}) - std::min({c.r, c.g, c.b}) > 0.05;
      green += c.g > c.r + 0.05 && c.g > c.b + 0.05;
    }
  const double n = static_cast<double>(im.width) * im.height;
  return {static_cast<double>(coloured) / n, static_cast<double>(green) / n};
}

// The unit square split along its diagonal (0,0)-(1,1) into two CCW triangles.
Tin unit_square() { return test::make_tin({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}}, {{0, 1, 2}, {0, 2, 3}}); }

// n x n cells of side h over [0, n h]^2, z = 0 except `bump` at vertex (bi, bj); every cell split along
// its "/" diagonal, except the cells touching the bump vertex when flip_around_bump.
Tin grid_tin(int n, double h, int bi, int bj, double bump, bool flip_around_bump) {
  std::vector<Vec3> v;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) v.push_back({i * h, j * h, (i == bi && j == bj) ? bump : 0.0});
  auto id = [&](int i, int j) { return static_cast<Index>(j * (n + 1) + i); };
  std::vector<Triangle> t;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const bool near = (i == bi || i + 1 == bi) && (j == bj || j + 1 == bj);
      if (flip_around_bump && near) {  // "\" diagonal
        t.push_back({id(i, j), id(i + 1, j), id(i, j + 1)});
        t.push_back({id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)});
      } else {
        t.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
        t.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
      }
    }
  return test::make_tin(std::move(v), std::move(t));
}

TEST(RenderWindow, ParsesAndSizes) {
  const Window w = parse_window("10, -5,30,5");
  EXPECT_EQ(w.xmin, 10);
  EXPECT_EQ(w.ymin, -5);
  EXPECT_EQ(w.xmax, 30);
  EXPECT_EQ(w.ymax, 5);
  for (const char* bad : {"", "1,2,3", "1,2,3,4,5", "1,2,a,4", "5,0,1,1", "0,0,1,0", "1,2,3,nan"})
    EXPECT_THROW(parse_window(bad), Error) << bad;
  const ImageSize s = image_size(w, 1000);  // 20 x 10 world units
  EXPECT_EQ(s.width, 1000);
  EXPECT_EQ(s.height, 500);
  const ImageSize t = image_size({0, 0, 1, 3}, 300);
  EXPECT_EQ(t.width, 100);
  EXPECT_EQ(t.height, 300);
  EXPECT_EQ(image_format_from_path("a/b.PNG"), ImageFormat::Png);
  EXPECT_EQ(image_format_from_path("b.svg"), ImageFormat::Svg);
  EXPECT_EQ(image_format_from_path("b.pdf"), ImageFormat::Pdf);
  EXPECT_THROW(image_format_from_path("b.jpg"), Error);
  EXPECT_THROW(image_format_from_path("png"), Error);
  // The default window holds every vertex with a margin.
  const Tin tin = test::random_terrain(200, 3);
  const Window d = tin_window(tin);
  for (const Vec3& p : tin.vertices) {
    EXPECT_GT(p.x, d.xmin);
    EXPECT_LT(p.x, d.xmax);
    EXPECT_GT(p.y, d.ymin);
    EXPECT_LT(p.y, d.ymax);
  }
}

TEST(RenderMap, ImagesHaveTheExpectedSizeAndHeaders) {
  const Tin tin = test::random_terrain(500, 7);
  MapOptions o;
  o.window = {0, 0, 100, 50};
  o.size_px = 300;
  RenderInfo info;
  const Image mem = decode_png(render_map_png(tin, {}, o, &info));
  EXPECT_EQ(mem.width, 300);
  EXPECT_EQ(mem.height, 150);
  EXPECT_EQ(info.size.width, 300);
  EXPECT_EQ(info.size.height, 150);

  test::TempDir tmp;
  render_map(tin, {}, o, tmp / "map.png");
  const Image file = read_png_file(tmp / "map.png");
  EXPECT_EQ(file.width, 300);
  EXPECT_EQ(file.height, 150);
  EXPECT_EQ(file.px, mem.px);  // the same picture either way

  render_map(tin, {}, o, tmp / "map.svg");
  const std::string svg = test::read_file(tmp / "map.svg");
  EXPECT_EQ(svg.rfind("<?xml", 0), 0u);
  EXPECT_NE(svg.find("<svg"), std::string::npos);
  EXPECT_NE(svg.find("viewBox=\"0 0 300 150\""), std::string::npos);
  render_map(tin, {}, o, tmp / "map.pdf");
  const std::string pdf = test::read_file(tmp / "map.pdf");
  EXPECT_EQ(pdf.rfind("%PDF-", 0), 0u);
  EXPECT_GT(pdf.size(), 1000u);

  // An existing file is kept unless overwrite; a failed render leaves no file (and no temporary).
  EXPECT_THROW(render_map(tin, {}, o, tmp / "map.png"), Error);
  EXPECT_NO_THROW(render_map(tin, {}, o, tmp / "map.png", true));
  EXPECT_THROW(render_map(tin, {}, o, tmp / "map.gif"), Error);
  EXPECT_THROW(render_map(tin, {}, o, tmp / "missing/map.png"), Error);
  EXPECT_FALSE(std::filesystem::exists(tmp / "map.gif"));
  std::size_t files = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(tmp.path)) ++files;
  EXPECT_EQ(files, 3u);
}

TEST(RenderMap, HillshadeAndTintAreNotBlank) {
  const Tin tin = test::random_terrain(2000, 11);
  std::vector<Image> im;
  for (const bool tint : {false, true}) {
    MapOptions o;
    o.size_px = 256;
    o.tint = tint;
    im.push_back(decode_png(render_map_png(tin, {}, o)));
    // The TIN covers nearly all of its bounding box; the default window adds 3 % on each side.
    EXPECT_GT(non_background_fraction(im.back(), im.back().width), 0.8) << "tint " << tint;
  }
  // The hillshade alone is grey; the tint colours nearly every pixel of the TIN, green on the low ground.
  EXPECT_NE(im[0].px, im[1].px);
  EXPECT_EQ(colouring(im[0]).coloured, 0.0);
  EXPECT_GT(colouring(im[1]).coloured, 0.75);
  EXPECT_GT(colouring(im[1]).green, 0.05);
}

TEST(RenderMap, HillshadeFollowsTheLight) {
  // Two planes meeting at a ridge along x = 1: the west face looks towards the north-west light.
  const Tin tin = test::make_tin({{0, 0, 0}, {1, 0, 1}, {2, 0, 0}, {2, 1, 0}, {1, 1, 1}, {0, 1, 0}},
                                 {{0, 1, 4}, {0, 4, 5}, {1, 2, 3}, {1, 3, 4}});
  MapOptions o;
  o.window = {0, 0, 2, 1};
  o.size_px = 200;
  o.scale_bar = false;
  const Image im = decode_png(render_map_png(tin, {}, o));
  // GDAL's formula: shade = n . l with n = (-gx, -gy, 1) / |n|, l = (-cos45 sin45, cos45 cos45, sin45).
  const double l[3] = {-0.5, 0.5, std::sqrt(0.5)};
  auto expected = [&](double gx) { return std::max(0.0, (-gx * l[0] + l[2]) / std::sqrt(gx * gx + 1)); };
  const double west = luminance(im.at(50, 50)), east = luminance(im.at(150, 50));
  EXPECT_GT(west, east);
  // The grey is 0.16 + 0.84 shade (lifted so shadows stay readable), rounded to 8 bits.
  EXPECT_NEAR(west, 0.16 + 0.84 * expected(1), 1.01 / 255);
  EXPECT_NEAR(east, 0.16 + 0.84 * expected(-1), 1.01 / 255);
}

TEST(RenderMap, DenseTinsAreShadedFromTheSampledSurface) {
  // 5000 points on the plane z = 0.5 x drawn 64 px wide: ~10 000 triangles for 4096 pixels, so the
  // shading comes from central differences of the sampled surface, which are exact on a plane.
  std::vector<Vec3> pts = test::random_points(5000, 4);
  for (Vec3& p : pts) p.z = 0.5 * p.x;
  const Tin tin = triangulate(std::move(pts)).tin;
  MapOptions o;
  o.size_px = 64;
  o.scale_bar = false;
  const Image im = decode_png(render_map_png(tin, {}, o));
  const double n = std::sqrt(1.25), shade = (0.5 * 0.5 + std::sqrt(0.5)) / n;  // n = (-0.5, 0, 1) / |n|
  std::size_t covered = 0;
  for (int j = 0; j < im.height; ++j)
    for (int i = 0; i < im.width; ++i) {
      const Rgb c = im.at(i, j);
      if (same_colour(c, kBackground)) continue;
      ++covered;
      ASSERT_NEAR(luminance(c), 0.16 + 0.84 * shade, 1.01 / 255) << i << "," << j;
    }
  EXPECT_GT(covered, 0.8 * im.width * im.height);
}

TEST(RenderMap, WireframeOfTwoTrianglesIsWhereTheEdgesAre) {
  const Tin tin = unit_square();
  for (const bool hillshade : {false, true}) {
    MapOptions o;
    // 200 px per unit, shifted half a pixel so that the sides and the diagonal pass through pixel centres:
    // world (x, y) is at pixel coordinates (200 x + 20.5, 220.5 - 200 y).
    o.window = {-0.1025, -0.0975, 1.0975, 1.1025};
    o.size_px = 240;
    o.hillshade = hillshade;
    o.wireframe = true;
    o.scale_bar = false;
    RenderInfo info;
    const Image im = decode_png(render_map_png(tin, {}, o, &info));
    EXPECT_EQ(info.edges_drawn, 5u);  // 4 sides + the shared diagonal, each once
    auto at = [&](double x, double y) {
      return im.at(static_cast<int>(std::floor(200 * x + 20.5)), static_cast<int>(std::floor(220.5 - 200 * y)));
    };
    const double inside = luminance(at(2.0 / 3, 1.0 / 3));
    EXPECT_NEAR(inside, luminance(at(1.0 / 3, 2.0 / 3)), 1e-9);
    if (!hillshade) {
      EXPECT_TRUE(same_colour(at(2.0 / 3, 1.0 / 3), kBackground));
      EXPECT_TRUE(same_colour(at(1.0 / 3, 2.0 / 3), kBackground));
    }
    EXPECT_TRUE(same_colour(at(-0.05, 0.5), kBackground));  // outside the TIN
    for (double t = 0.1; t < 0.95; t += 0.05) {
      EXPECT_LT(luminance(at(t, t)), inside - 0.2) << "diagonal at " << t << " hillshade " << hillshade;
      EXPECT_LT(luminance(at(t, 0)), inside - 0.2) << "bottom side at " << t;
      EXPECT_LT(luminance(at(1, t)), inside - 0.2) << "right side at " << t;
      // Off the edges by 0.05 (10 px): untouched.
      EXPECT_NEAR(luminance(at(t, t - 0.05)), inside, 1e-9) << t;
      EXPECT_NEAR(luminance(at(t - 0.05, t)), inside, 1e-9) << t;
    }
  }
}

TEST(RenderMap, WireframeIsSkippedWhenTooDense) {
  const Tin tin = test::random_terrain(3000, 5);
  MapOptions o;
  o.size_px = 200;
  o.wireframe = true;
  o.max_edges = 1000;
  RenderInfo info;
  render_map_png(tin, {}, o, &info);
  EXPECT_TRUE(info.wireframe_skipped);
  ASSERT_EQ(info.warnings.size(), 1u);
  // The warning counts every edge in the window: here all of them (counted from the neighbour table).
  std::size_t boundary = 0;
  for (const Triangle& nb : tin.neighbours)
    for (Index n : nb) boundary += n == kNone;
  const std::size_t edges = (3 * tin.triangles.size() + boundary) / 2;
  auto names_count = [](const RenderInfo& i, std::size_t n) {
    return !i.warnings.empty() && i.warnings[0].find("skipped: " + std::to_string(n) + " edges") != std::string::npos;
  };
  EXPECT_TRUE(names_count(info, edges)) << info.warnings[0];
  // A window that leaves part of the TIN out: the edges whose box meets it, read from their corners.
  Window most = tin_window(tin, 0);
  most.xmax -= 0.3 * most.width();
  std::size_t meeting = 0;
  for (std::size_t t = 0; t < tin.triangles.size(); ++t)
    for (Index i = 0; i < 3; ++i) {
      const Index n = tin.neighbours[t][i];
      if (n != kNone && n < static_cast<Index>(t)) continue;
      const Vec3 &p = tin.vertices[tin.triangles[t][next3(i)]], &q = tin.vertices[tin.triangles[t][prev3(i)]];
      meeting += std::max(p.x, q.x) >= most.xmin && std::min(p.x, q.x) <= most.xmax &&
                 std::max(p.y, q.y) >= most.ymin && std::min(p.y, q.y) <= most.ymax;
    }
  ASSERT_GT(meeting, 1000u);
  ASSERT_LT(meeting, edges);
  o.window = most;
  info = {};
  render_map_png(tin, {}, o, &info);
  EXPECT_TRUE(names_count(info, meeting)) << (info.warnings.empty() ? "" : info.warnings[0]);
  // With room for them all, the overview draws every edge.
  o.window = {};
  o.max_edges = edges;
  info = {};
  render_map_png(tin, {}, o, &info);
  EXPECT_FALSE(info.wireframe_skipped);
  EXPECT_EQ(info.edges_drawn, edges);
  // A window on a corner holds few enough.
  o.window = {0, 0, 10, 10};
  o.max_edges = 1000;
  info = {};
  render_map_png(tin, {}, o, &info);
  EXPECT_FALSE(info.wireframe_skipped);
  EXPECT_GT(info.edges_drawn, 0u);
  EXPECT_LT(info.edges_drawn, 1000u);
}

TEST(RenderMap, ContoursAreDrawnAlongTheirPoints) {
  // A hand-made contour: a horizontal line at y = 0.5 over the unit square; the 5th level is thicker.
  const Tin tin = unit_square();
  std::vector<ContourLine> lines(2);
  lines[0].level = 1, lines[0].level_index = 1, lines[0].points = {{0, 0.5, 1}, {1, 0.5, 1}};
  lines[1].level = 5, lines[1].level_index = 5, lines[1].points = {{0.5, 0, 5}, {0.5, 1, 5}};
  MapOptions o;
  o.window = {0, 0, 1, 1};
  o.size_px = 200;
  o.hillshade = false;
  o.scale_bar = false;
  o.index_interval = 5;
  RenderInfo info;
  const Image im = decode_png(render_map_png(tin, lines, o, &info));
  EXPECT_EQ(info.contour_lines, 2u);
  // Pixel row 100 straddles y = 0.5 (the line's centre is on the row boundary): the two rows 99 and 100
  // share its colour; column 100 likewise for x = 0.5.
  auto darkness = [&](int i, int j) { return 1 - luminance(im.at(i, j)); };
  EXPECT_GT(darkness(40, 99) + darkness(40, 100), 0.2);
  EXPECT_GT(darkness(99, 40) + darkness(100, 40), darkness(40, 99) + darkness(40, 100));  // index: thicker
  const Rgb c = im.at(100, 40);
  EXPECT_GT(c.r, c.b);  // brown
  EXPECT_TRUE(same_colour(im.at(40, 40), kBackground));
}

TEST(RenderMap, BreaklinesAndTheBoundaryAreDrawnInTheirColours) {
  // The unit square in a window with a margin; a breakline across it at y = 0.5.
  const Tin tin = unit_square();
  MapOptions o;
  o.window = {-0.25, -0.25, 1.25, 1.25};
  o.size_px = 300;
  o.hillshade = false;
  o.scale_bar = false;
  const Image plain = decode_png(render_map_png(tin, {}, o));
  o.breaklines = {{{0.1, 0.5, 0}, {0.9, 0.5, 0}}};
  o.boundary = true;
  const Image im = decode_png(render_map_png(tin, {}, o));
  // x = 0.5 is column 150, y = 0.5 rows 149/150; the square's left side x = 0 column 50, bottom y = 0 row 250.
  auto blue = [](const Rgb& c) { return c.b > c.r + 0.3 && c.b > c.g + 0.2; };
  auto purple = [](const Rgb& c) { return c.r > c.g + 0.2 && c.b > c.g + 0.3; };
  EXPECT_TRUE(blue(im.at(150, 149)) || blue(im.at(150, 150)));
  EXPECT_TRUE(purple(im.at(49, 150)) || purple(im.at(50, 150)));
  EXPECT_TRUE(purple(im.at(150, 249)) || purple(im.at(150, 250)));
  EXPECT_TRUE(same_colour(plain.at(150, 149), kBackground) && same_colour(plain.at(50, 150), kBackground));
  EXPECT_TRUE(same_colour(im.at(100, 100), kBackground));  // nothing else drawn
}

// A boundary of more edges than one stroke batch takes (2 202 along a strip 1100 m long and 1 m wide):
// every batch is drawn, the last one too, from end to end of the strip.
TEST(RenderMap, ALongBoundaryIsDrawnWholeInBatches) {
  Tin tin;
  constexpr int kCells = 1100;
  for (int i = 0; i <= kCells; ++i) tin.vertices.push_back({double(i), 0, 0}), tin.vertices.push_back({double(i), 1, 0});
  for (Index i = 0; i < kCells; ++i) {
    const Index a = 2 * i, b = 2 * i + 1, c = 2 * i + 2, d = 2 * i + 3;  // (i, 0), (i, 1), (i + 1, 0), (i + 1, 1)
    tin.triangles.push_back({a, c, d});
    tin.triangles.push_back({a, d, b});
  }
  build_neighbours(tin);
  MapOptions o;
  o.window = {-10, -50, 1110, 51};
  o.size_px = 560;  // half a pixel a metre: the strip is one line of the boundary's colour
  o.hillshade = false;
  o.scale_bar = false;
  o.boundary = true;
  const Image im = decode_png(render_map_png(tin, {}, o));
  auto purple = [](const Rgb& c) { return c.r > c.g + 0.2 && c.b > c.g + 0.3; };
  std::size_t drawn = 0, columns = 0;
  for (int i = 0; i < im.width; ++i) {
    const double x = -10 + (i + 0.5) * 1120.0 / im.width;
    if (x < 1 || x > kCells - 1) continue;
    ++columns;
    for (int j = 0; j < im.height; ++j)
      if (purple(im.at(i, j))) {
        ++drawn;
        break;
      }
  }
  EXPECT_GT(columns, 500u);
  EXPECT_EQ(drawn, columns);
}

TEST(RenderDifference, IdenticalTinsAreAllZeroColour) {
  const Tin a = test::random_terrain(1500, 9);
  Tin b = a;
  for (Triangle& t : b.triangles) t = {t[1], t[2], t[0]};  // the same surface stored another way
  build_neighbours(b);
  DifferenceOptions o;
  o.size_px = 200;
  o.scale_bar = false;
  o.outline = false;
  RenderInfo info;
  const Image im = decode_png(render_difference_png(a, b, o, &info));
  EXPECT_EQ(info.max_difference, 0);
  EXPECT_EQ(im.width, 200 + difference_legend_width(200));
  EXPECT_EQ(im.height, 200);
  const Rgb zero = difference_colour(0);
  std::size_t zeros = 0;
  for (int j = 0; j < im.height; ++j)
    for (int i = 0; i < 200; ++i) {
      const Rgb c = im.at(i, j);
      ASSERT_TRUE(same_colour(c, zero) || same_colour(c, kBackground)) << i << "," << j;
      zeros += same_colour(c, zero);
    }
  EXPECT_GT(zeros, 0.8 * 200 * 200);
}

TEST(RenderDifference, ShowsTheBumpAndItsSize) {
  // Flipping the 4 cells around a 5 m bump changes the surface by up to 2.5 m (at the cell centres).
  const Tin a = grid_tin(20, 5, 14, 6, 5.0, false), b = grid_tin(20, 5, 14, 6, 5.0, true);
  DifferenceOptions o;
  o.window = {0, 0, 100, 100};
  o.size_px = 400;
  RenderInfo info;
  const Image im = decode_png(render_difference_png(a, b, o, &info));
  EXPECT_LE(info.max_difference, 2.5 + 1e-9);
  EXPECT_GT(info.max_difference, 2.3);
  // Cell centre (72.5, 32.5) is at pixel (290, 270): the top of the ramp; far away: zero.
  EXPECT_LT(luminance(im.at(290, 269)), luminance(difference_colour(0)) - 0.3);
  EXPECT_TRUE(same_colour(im.at(100, 100), difference_colour(0)));
}

TEST(RenderDifference, MostChangedWindowFindsTheBump) {
  const Tin a = grid_tin(20, 5, 14, 6, 5.0, false), b = grid_tin(20, 5, 14, 6, 5.0, true);
  const Window w = most_changed_window(a, b);  // 1/8 of the 100 m extent
  EXPECT_NEAR(w.width(), 12.5, 1e-9);
  EXPECT_NEAR(w.height(), 12.5, 1e-9);
  // The changed area is the 10 x 10 m square around the bump vertex (70, 30).
  EXPECT_NEAR((w.xmin + w.xmax) / 2, 70, 2.5);
  EXPECT_NEAR((w.ymin + w.ymax) / 2, 30, 2.5);
  // Identical TINs: the centre.
  const Window c = most_changed_window(a, a, 0.25);
  EXPECT_NEAR((c.xmin + c.xmax) / 2, 50, 1e-9);
  EXPECT_NEAR((c.ymin + c.ymax) / 2, 50, 1e-9);
  EXPECT_NEAR(c.width(), 25, 1e-9);
  // A bump in a corner: the window stays inside the extent.
  const Tin d = grid_tin(20, 5, 1, 19, 5.0, false), e = grid_tin(20, 5, 1, 19, 5.0, true);
  const Window k = most_changed_window(d, e);
  EXPECT_GE(k.xmin, 0);
  EXPECT_LE(k.ymax, 100);
  EXPECT_LT(k.xmin, 5);
  EXPECT_GT(k.ymax, 95);
}

TEST(RenderDifference, FromEachTinsSamplesTheSamePictureAndWindow) {
  // What tiles merge does, with one TIN in memory at a time: each sampled alone, then compared.
  const Tin a = grid_tin(20, 5, 14, 6, 5.0, false), b = grid_tin(20, 5, 14, 6, 5.0, true);
  DifferenceOptions o;
  o.size_px = 300;
  const DifferenceSamples sa = difference_samples(a, o), sb = difference_samples(b, o);
  const Window w = most_changed_window(a, b), ws = most_changed_window(a, sa, sb);
  EXPECT_EQ(ws.xmin, w.xmin);
  EXPECT_EQ(ws.ymin, w.ymin);
  EXPECT_EQ(ws.xmax, w.xmax);
  EXPECT_EQ(ws.ymax, w.ymax);
  EXPECT_NEAR((ws.xmin + ws.xmax) / 2, 70, 2.5);  // on the bump, not the centre
  o.highlight = {w};
  RenderInfo info, info_s;
  EXPECT_EQ(render_difference_png(a, sa, sb, o, &info_s), render_difference_png(a, b, o, &info));
  EXPECT_EQ(info_s.max_difference, info.max_difference);
  EXPECT_GT(info_s.max_difference, 2.3);
  // And the report's figures from the grids of each TIN.
  const Grid g = grid_over(a, 10'000);
  const auto [zmin, zmax] = height_range(a);
  const TinDifference d = tin_difference(a, b, g), ds = tin_difference(sample_grid(a, g), sample_grid(b, g), g, zmax - zmin);
  EXPECT_EQ(ds.nodes, d.nodes);
  EXPECT_EQ(ds.changed, d.changed);
  EXPECT_EQ(ds.max_abs, d.max_abs);
  EXPECT_EQ(ds.rms, d.rms);
  EXPECT_GT(ds.changed, 0u);
}

TEST(RenderChart, HistogramChartIsNotBlank) {
  const Tin a = test::random_terrain(800, 2);
  Tin b = test::random_terrain(800, 3);
  const DihedralHistogram ha = dihedral_histogram(a), hb = dihedral_histogram(b);
  ChartOptions o;
  o.width = 600, o.height = 400;
  const Image im = decode_png(render_histogram_chart_png(ha, hb, o));
  EXPECT_EQ(im.width, 600);
  EXPECT_EQ(im.height, 400);
  EXPECT_GT(non_background_fraction(im, im.width), 0.05);
  // Both series' colours appear.
  std::size_t blue = 0, orange = 0;
  for (int j = 0; j < im.height; ++j)
    for (int i = 0; i < im.width; ++i) {
      const Rgb c = im.at(i, j);
      blue += c.b > c.r + 0.1;
      orange += c.r > c.b + 0.3;
    }
  EXPECT_GT(blue, 500u);
  EXPECT_GT(orange, 500u);
  test::TempDir tmp;
  render_histogram_chart(ha, hb, o, tmp / "h.svg");
  EXPECT_NE(test::read_file(tmp / "h.svg").find("<svg"), std::string::npos);
  DihedralHistogram bad = hb;
  bad.edges_deg.pop_back();
  bad.counts.pop_back();
  EXPECT_THROW(render_histogram_chart_png(ha, bad, o), Error);
}

TEST(RenderCli, RendersTheRoadTinAtTheGivenSize) {
  test::TempDir tmp;
  const std::string road = std::string(TINOPT_SOURCE_DIR) + "/testdata/road.xyz", tin = tmp / "road.ply";
  auto r = test::run_tinopt("triangulate -q '" + road + "' -o '" + tin + "'", tmp);
  ASSERT_EQ(r.status, 0) << r.err;
  // The road extent is a 200 m square: a square image.
  r = test::run_tinopt("render '" + tin + "' -o '" + tmp / "a.png" + "' --size 300 --hillshade --contours -i 1 --wireframe", tmp);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("300 x 300"), std::string::npos) << r.err;
  const Image a = read_png_file(tmp / "a.png");
  EXPECT_EQ(a.width, 300);
  EXPECT_EQ(a.height, 300);
  EXPECT_GT(non_background_fraction(a, a.width), 0.8);
  // A 100 x 50 m window: twice as wide as high.
  r = test::run_tinopt("render -q '" + tin + "' -o '" + tmp / "b.png" + "' --size 400 --window 500050,5400050,500150,5400100",
                       tmp);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(r.err.empty()) << r.err;
  const Image b = read_png_file(tmp / "b.png");
  EXPECT_EQ(b.width, 400);
  EXPECT_EQ(b.height, 200);
  EXPECT_GT(non_background_fraction(b, b.width), 0.95);  // all inside the TIN
  r = test::run_tinopt("render -q '" + tin + "' -o '" + tmp / "c.svg" + "' --tint --hillshade", tmp);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(test::read_file(tmp / "c.svg").find("<svg"), std::string::npos);
  // --tint colours the same window that --hillshade alone leaves grey.
  r = test::run_tinopt("render -q '" + tin + "' -o '" + tmp / "d.png" + "' --size 200 --hillshade", tmp);
  ASSERT_EQ(r.status, 0) << r.err;
  r = test::run_tinopt("render -q '" + tin + "' -o '" + tmp / "e.png" + "' --size 200 --hillshade --tint", tmp);
  ASSERT_EQ(r.status, 0) << r.err;
  const Image grey = read_png_file(tmp / "d.png"), tinted = read_png_file(tmp / "e.png");
  ASSERT_EQ(tinted.px.size(), grey.px.size());
  EXPECT_NE(tinted.px, grey.px);
  EXPECT_EQ(colouring(grey).coloured, 0.0);
  EXPECT_GT(colouring(tinted).coloured, 0.75);
}

TEST(RenderCli, ErrorsLeaveNoFile) {
  test::TempDir tmp;
  const std::string tin = tmp / "t.ply";
  {
    std::ofstream out(tin);
    out << "ply\nformat ascii 1.0\nelement vertex 3\nproperty double x\nproperty double y\nproperty double z\n"
           "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 1\n3 0 1 2\n";
  }
  struct Case {
    std::string args, output, message;
  };
  const std::vector<Case> cases{
      {"--size 100", "x.jpg", "unknown image format"},
      {"--window 0,0,1", "x.png", "--window"},
      {"--window 1,0,0,1", "x.png", "xmin < xmax"},
      {"--size 0", "x.png", "--size"},
  };
  for (const Case& c : cases) {
    const auto r = test::run_tinopt("render '" + tin + "' -o '" + tmp / c.output + "' " + c.args, tmp);
    EXPECT_EQ(r.status, 1) << c.args;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << c.args << ": " << r.err;
    EXPECT_FALSE(std::filesystem::exists(tmp / c.output)) << c.args;
  }
  auto r = test::run_tinopt("render '" + tmp / "missing.ply" + "' -o '" + tmp / "m.png" + "'", tmp);
  EXPECT_EQ(r.status, 1);
  EXPECT_FALSE(std::filesystem::exists(tmp / "m.png"));
  // An existing output is kept without --overwrite, replaced with it.
  test::write_file(tmp / "old.png", "keep");
  r = test::run_tinopt("render '" + tin + "' -o '" + tmp / "old.png" + "'", tmp);
  EXPECT_EQ(r.status, 1);
  EXPECT_EQ(test::read_file(tmp / "old.png"), "keep");
  r = test::run_tinopt("render -q '" + tin + "' -o '" + tmp / "old.png" + "' --overwrite --size 64", tmp);
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(read_png_file(tmp / "old.png").width, 64);
  std::size_t files = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(tmp.path)) ++files;
  EXPECT_EQ(files, 4u);  // t.ply, old.png, stdout.txt, stderr.txt: no temporaries left
}

// A zoomed map scans only the triangles near its window: exactly those whose bounding box meets it.
TEST(RenderMap, TrianglesMeetingAWindowAreTheBoundingBoxTest) {
  const Tin tin = test::random_terrain(3000, 8);
  const Window w{30, 40, 45, 52};
  const render_detail::TriangleSet set = render_detail::triangles_meeting(tin, w);
  ASSERT_FALSE(set.all);
  std::vector<Index> brute;
  for (std::size_t t = 0; t < tin.triangles.size(); ++t) {
    const Vec3 &a = tin.vertices[tin.triangles[t][0]], &b = tin.vertices[tin.triangles[t][1]],
               &c = tin.vertices[tin.triangles[t][2]];
    if (std::max({a.x, b.x, c.x}) >= w.xmin && std::min({a.x, b.x, c.x}) <= w.xmax &&
        std::max({a.y, b.y, c.y}) >= w.ymin && std::min({a.y, b.y, c.y}) <= w.ymax)
      brute.push_back(static_cast<Index>(t));
  }
  EXPECT_EQ(set.some, brute);
  EXPECT_GT(brute.size(), 50u);
  EXPECT_LT(brute.size(), tin.triangles.size() / 10);
  EXPECT_TRUE(render_detail::triangles_meeting(tin, tin_window(tin)).all);  // nothing to leave out
}

}  // namespace
}  // namespace tinopt
