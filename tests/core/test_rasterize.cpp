// Rasterising a TIN into a GeoTIFF, and the TIN's polygons as an OGR layer: values against analytic and
// brute-force expectations, the file read back with GDAL/OGR.
#include "core/rasterize.h"

#include <gtest/gtest.h>

#include <gdal_priv.h>
#include <ogr_spatialref.h>
#include <ogrsf_frmts.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/fork_join.h"
#include "crs/gdal_util.h"
#include "io/geotiff_writer.h"
#include "mesh_fixtures.h"
#include "test_util.h"
#include "io/tin_io.h"
#include "core/tin_sample.h"

using namespace tinopt;

namespace {

constexpr float kNodata = -9999;

// The whole raster in memory, as the CLI would write it.
std::vector<float> raster_of(const Tin& tin, const RasterGrid& g, std::size_t band_rows = 256,
                             RasterSummary* summary = nullptr) {
  std::vector<float> out(g.width * g.height, 12345);
  std::size_t next_row = 0;
  const RasterSummary s = rasterize(tin, g, kNodata, band_rows, [&](std::size_t row0, std::size_t rows, const float* v) {
    EXPECT_EQ(row0, next_row);  // bands in order, top to bottom, without gaps
    next_row = row0 + rows;
    std::copy(v, v + rows * g.width, out.begin() + static_cast<std::ptrdiff_t>(row0 * g.width));
  });
  EXPECT_EQ(next_row, g.height);
  if (summary) *summary = s;
  return out;
}

// Two float steps at the value's magnitude: the double result rounded to float, plus slack for the
// rounding of the interpolation itself.
double float_tolerance(double z) { return 2 * std::ldexp(1.0, std::ilogb(std::max(std::abs(z), 1e-30)) - 23); }

// Brute force: the triangle holding (x, y) with all barycentric weights >= margin, and z there; or, when
// every triangle has a weight below -margin at (x, y), "outside". Otherwise (on an edge) undecided.
enum class Where { Inside, Outside, Edge };
Where locate(const Tin& tin, double x, double y, double& z) {
  const double margin = 1e-9;
  bool near = false;
  for (const Triangle& t : tin.triangles) {
    const Vec3 &a = tin.vertices[t[0]], &b = tin.vertices[t[1]], &c = tin.vertices[t[2]];
    const long double det = (long double)(b.x - a.x) * (c.y - a.y) - (long double)(b.y - a.y) * (c.x - a.x);
    const long double wb = ((long double)(x - a.x) * (c.y - a.y) - (long double)(y - a.y) * (c.x - a.x)) / det;
    const long double wc = ((long double)(b.x - a.x) * (y - a.y) - (long double)(b.y - a.y) * (x - a.x)) / det;
    const long double wa = 1 - wb - wc;
    const long double lo = std::min({wa, wb, wc});
    if (lo >= margin) {
      z = static_cast<double>(wa * a.z + wb * b.z + wc * c.z);
      return Where::Inside;
    }
    if (lo > -margin) near = true;
  }
  return near ? Where::Edge : Where::Outside;
}

Tin utm_terrain(std::size_t n, std::uint64_t seed) {
  Tin tin = test::random_terrain(n, seed);
  for (Vec3& v : tin.vertices) {
    v.x += 500000;
    v.y += 5400000;
  }
  return tin;
}

}  // namespace

TEST(RasterGrid, DefaultBoundsSnapOutwardToTheResolution) {
  Tin tin;
  tin.vertices = {{10.2, 20.7, 0}, {13.9, 20.7, 0}, {10.2, 25.1, 0}};
  tin.triangles = {{0, 1, 2}};
  const RasterGrid g = raster_grid_for(tin, 0.5);
  EXPECT_EQ(g.xmin, 10.0);
  EXPECT_EQ(g.xmax(), 14.0);
  EXPECT_EQ(g.ymax, 25.5);
  EXPECT_EQ(g.ymin(), 20.5);
  EXPECT_EQ(g.width, 8u);
  EXPECT_EQ(g.height, 10u);
  const auto gt = g.geotransform();
  EXPECT_EQ(gt, (std::array<double, 6>{10.0, 0.5, 0, 25.5, 0, -0.5}));
}

TEST(RasterGrid, BoundsGrowToWholePixelsEastAndSouth) {
  const RasterGrid g = raster_grid(0, 0, 10.2, 5, 1);
  EXPECT_EQ(g.width, 11u);  // 10.2 m needs 11 pixels
  EXPECT_EQ(g.height, 5u);
  EXPECT_EQ(g.xmin, 0.0);
  EXPECT_EQ(g.ymax, 5.0);
  EXPECT_EQ(raster_grid(0, 0, 0.3, 0.3, 0.1).width, 3u);  // 0.3 / 0.1 = 2.9999999999999996: three pixels
  EXPECT_THROW(raster_grid(0, 0, 10, 10, 0), Error);
  EXPECT_THROW(raster_grid(0, 0, 10, 10, -1), Error);
  EXPECT_THROW(raster_grid(5, 0, 5, 10, 1), Error);
  try {
    raster_grid(0, 0, 100000, 100000, 1);  // 1e10 pixels
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("too large"), std::string::npos) << m;
    EXPECT_NE(m.find("use a resolution of 2.2 or more"), std::string::npos) << m;  // sqrt(1e10 / 2^31) = 2.16
  }
}

TEST(Rasterize, PlaneIsExactAtEveryPixel) {
  Tin tin = utm_terrain(400, 11);
  auto plane = [](double x, double y) { return 120 + 0.3 * (x - 500000) - 0.2 * (y - 5400000); };
  for (Vec3& v : tin.vertices) v.z = plane(v.x, v.y);
  const RasterGrid g = raster_grid_for(tin, 0.7);
  RasterSummary s;
  const std::vector<float> r = raster_of(tin, g, 16, &s);
  std::size_t inside = 0, checked = 0;
  for (std::size_t j = 0; j < g.height; ++j)
    for (std::size_t i = 0; i < g.width; ++i) {
      const double x = g.xmin + (static_cast<double>(i) + 0.5) * g.res;
      const double y = g.ymax - (static_cast<double>(j) + 0.5) * g.res;
      const float v = r[j * g.width + i];
      double z;
      const Where w = locate(tin, x, y, z);
      if (w == Where::Edge) continue;
      ++checked;
      if (w == Where::Outside) {
        EXPECT_EQ(v, kNodata) << i << "," << j;
        continue;
      }
      ++inside;
      const double expected = plane(x, y);
      ASSERT_NEAR(v, static_cast<float>(expected), float_tolerance(expected)) << i << "," << j;
    }
  EXPECT_GT(inside, g.width * g.height / 2);
  EXPECT_GT(checked, g.width * g.height * 9 / 10);
  EXPECT_EQ(s.pixels, g.width * g.height);
  EXPECT_GE(s.pixels_with_data, inside);
  EXPECT_LE(s.pixels_with_data, inside + (g.width * g.height - checked));
}

TEST(Rasterize, RandomTinMatchesBarycentricEvaluation) {
  const Tin tin = utm_terrain(300, 5);
  const RasterGrid g = raster_grid(500000 - 3.3, 5400000 - 2.1, 500000 + 104.9, 5400000 + 101.7, 0.9);
  const std::vector<float> r = raster_of(tin, g, 7);
  std::size_t inside = 0, outside = 0;
  Rng rng(9);
  for (int k = 0; k < 3000; ++k) {
    const auto i = static_cast<std::size_t>(rng.uniform(0, static_cast<double>(g.width)));
    const auto j = static_cast<std::size_t>(rng.uniform(0, static_cast<double>(g.height)));
    const double x = g.xmin + (static_cast<double>(i) + 0.5) * g.res, y = g.ymax - (static_cast<double>(j) + 0.5) * g.res;
    double z;
    const Where w = locate(tin, x, y, z);
    const float v = r[j * g.width + i];
    if (w == Where::Inside) {
      ++inside;
      ASSERT_NEAR(v, z, float_tolerance(z) + 1e-9) << i << "," << j;
    } else if (w == Where::Outside) {
      ++outside;
      ASSERT_EQ(v, kNodata) << i << "," << j;
    }
  }
  EXPECT_GT(inside, 2000u);
  EXPECT_GT(outside, 50u);  // the bounds reach past the hull on every side
}

TEST(Rasterize, BandsDoNotChangeValuesAndMatchSampleGrid) {
  const Tin tin = utm_terrain(500, 3);
  const RasterGrid g = raster_grid_for(tin, 0.37);
  const std::vector<float> one = raster_of(tin, g, g.height), banded = raster_of(tin, g, 5);
  EXPECT_EQ(one, banded);
  // sample_grid on the same nodes, rows running south.
  const Grid grid{.x0 = g.xmin + 0.5 * g.res, .y0 = g.ymax - 0.5 * g.res, .dx = g.res, .dy = -g.res, .nx = g.width, .ny = g.height};
  const std::vector<double> z = sample_grid(tin, grid);
  for (std::size_t k = 0; k < z.size(); ++k)
    ASSERT_EQ(one[k], std::isnan(z[k]) ? kNodata : static_cast<float>(z[k])) << k;
}

TEST(SampleGrid, TwoThreadsGiveTheOneThreadValuesAlsoOnSharedEdges) {
  // A lattice TIN large enough for two threads, its lower triangles first and the upper ones second, so that
  // every diagonal joins the two halves; nodes at every vertex and edge midpoint. A node two triangles cover
  // takes the later one's value, and the two differ in their last bits on some nodes.
  const std::size_t n = 250;
  Tin tin;
  std::uint64_t state = 7;
  for (std::size_t j = 0; j < n; ++j)
    for (std::size_t i = 0; i < n; ++i) {
      state = state * 6364136223846793005ull + 1442695040888963407ull;
      tin.vertices.push_back({500000.0 + 3.0 * static_cast<double>(i), 5400000.0 + 3.0 * static_cast<double>(j),
                              100 + static_cast<double>(state >> 40) * 1e-6});
    }
  const auto v = [&](std::size_t i, std::size_t j) { return static_cast<Index>(j * n + i); };
  for (int upper : {0, 1})
    for (std::size_t j = 0; j + 1 < n; ++j)
      for (std::size_t i = 0; i + 1 < n; ++i)
        tin.triangles.push_back(upper ? Triangle{v(i, j), v(i + 1, j + 1), v(i, j + 1)}
                                      : Triangle{v(i, j), v(i + 1, j), v(i + 1, j + 1)});
  ASSERT_TRUE(worth_two_threads(tin.triangles.size()));
  const Grid g{.x0 = 500000, .y0 = 5400000, .dx = 1.5, .dy = 1.5, .nx = 2 * n - 1, .ny = 2 * n - 1};
  std::vector<Index> all(tin.triangles.size()), first(all.size() / 2), second(all.size() - all.size() / 2);
  for (std::size_t t = 0; t < all.size(); ++t) all[t] = static_cast<Index>(t);
  std::copy(all.begin(), all.begin() + static_cast<std::ptrdiff_t>(first.size()), first.begin());
  std::copy(all.begin() + static_cast<std::ptrdiff_t>(first.size()), all.end(), second.begin());
  const std::vector<double> two = sample_grid(tin, g), one = sample_grid(tin, g, all);
  const std::vector<double> a = sample_grid(tin, g, first), b = sample_grid(tin, g, second);
  ASSERT_EQ(two.size(), one.size());
  std::size_t ties = 0;
  for (std::size_t k = 0; k < one.size(); ++k) {
    ASSERT_EQ(std::memcmp(&two[k], &one[k], sizeof(double)), 0) << k << ": " << two[k] << " " << one[k];
    ties += !std::isnan(a[k]) && !std::isnan(b[k]) && a[k] != b[k];
  }
  EXPECT_GT(ties, 100u);  // what the test is about
}

TEST(Rasterize, CentresOnEdgesAndOnTheHullAreNotLost) {
  // A square of two triangles; pixel centres on the diagonal, on the hull and on the corners.
  Tin tin;
  tin.vertices = {{0, 0, 1}, {10, 0, 2}, {10, 10, 3}, {0, 10, 4}};
  tin.triangles = {{0, 1, 2}, {0, 2, 3}};
  const RasterGrid g = raster_grid(-0.25, -0.25, 10.25, 10.25, 0.5);  // centres at 0, 0.5, ..., 10
  RasterSummary s;
  const std::vector<float> r = raster_of(tin, g, 256, &s);
  EXPECT_EQ(g.width, 21u);
  EXPECT_EQ(s.pixels_with_data, 21u * 21u);
  EXPECT_EQ(r[0], 4.0f);                                   // north-west corner (0, 10)
  EXPECT_EQ(r[20], 3.0f);                                  // north-east (10, 10)
  EXPECT_EQ(r[20 * 21], 1.0f);                             // south-west (0, 0)
  EXPECT_NEAR(r[10 * 21 + 10], 2.0f, 1e-6);               // centre (5, 5), on the diagonal 1 -> 3
  const RasterGrid outer = raster_grid(-5, -5, 15, 15, 1);  // centres at -4.5 ... 14.5, never on the hull
  RasterSummary so;
  raster_of(tin, outer, 3, &so);
  EXPECT_EQ(so.pixels_with_data, 100u);
}

TEST(Rasterize, GeoTiffReadBackWithGdal) {
  test::TempDir tmp;
  Tin tin = utm_terrain(200, 8);
  tin.crs = "EPSG:25832";
  const RasterGrid g = raster_grid_for(tin, 0.5);
  const std::vector<float> expected = raster_of(tin, g);
  const std::string path = tmp / "dem.tif";
  {
    GeoTiffWriter w(path, g.width, g.height, g.geotransform(), {.crs = tin.crs, .nodata = kNodata});
    rasterize(tin, g, kNodata, GeoTiffWriter::kTile,
              [&](std::size_t row0, std::size_t rows, const float* v) { w.write_rows(row0, rows, v); });
    EXPECT_FALSE(std::filesystem::exists(path));  // not before commit()
    w.commit();
  }
  // Only the GeoTIFF: no temporary, no .aux.xml sidecar.
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(tmp.path), std::filesystem::directory_iterator()), 1);
  gdal_register_once();
  std::unique_ptr<GDALDataset> ds(GDALDataset::Open(path.c_str(), GDAL_OF_RASTER | GDAL_OF_READONLY));
  ASSERT_TRUE(ds);
  EXPECT_EQ(ds->GetRasterXSize(), static_cast<int>(g.width));
  EXPECT_EQ(ds->GetRasterYSize(), static_cast<int>(g.height));
  double gt[6];
  ASSERT_EQ(ds->GetGeoTransform(gt), CE_None);
  EXPECT_EQ(std::vector<double>(gt, gt + 6), std::vector<double>({g.xmin, 0.5, 0, g.ymax, 0, -0.5}));
  OGRSpatialReference want;
  want.importFromEPSG(25832);
  ASSERT_TRUE(ds->GetSpatialRef());
  EXPECT_TRUE(ds->GetSpatialRef()->IsSame(&want));
  GDALRasterBand* band = ds->GetRasterBand(1);
  EXPECT_EQ(band->GetRasterDataType(), GDT_Float32);
  int has_nodata = 0;
  EXPECT_EQ(band->GetNoDataValue(&has_nodata), kNodata);
  EXPECT_TRUE(has_nodata);
  int bx, by;
  band->GetBlockSize(&bx, &by);
  EXPECT_EQ(bx, 256);
  EXPECT_EQ(by, 256);
  const char* compression = ds->GetMetadataItem("COMPRESSION", "IMAGE_STRUCTURE");
  EXPECT_STREQ(compression, "DEFLATE");
  const char* aop = ds->GetMetadataItem("AREA_OR_POINT");
  EXPECT_STREQ(aop, "Area");
  std::vector<float> back(g.width * g.height);
  ASSERT_EQ(band->RasterIO(GF_Read, 0, 0, static_cast<int>(g.width), static_cast<int>(g.height), back.data(),
                           static_cast<int>(g.width), static_cast<int>(g.height), GDT_Float32, 0, 0, nullptr),
            CE_None);
  EXPECT_EQ(back, expected);
}

TEST(Rasterize, UncommittedGeoTiffLeavesNothing) {
  test::TempDir tmp;
  {
    GeoTiffWriter w(tmp / "x.tif", 10, 10, {0, 1, 0, 10, 0, -1}, {});
    std::vector<float> v(100, 1);
    w.write_rows(0, 10, v.data());
  }
  EXPECT_TRUE(std::filesystem::is_empty(tmp.path));
}

TEST(Rasterize, Cli) {
  test::TempDir tmp;
  const std::string road = std::string(TINOPT_SOURCE_DIR) + "/testdata/road.xyz";
  const std::string xml = tmp / "road.xml", tif = tmp / "dem.tif";
  auto r = test::run_tinopt("triangulate -q '" + road + "' -o '" + xml + "'", tmp);
  ASSERT_EQ(r.status, 0) << r.err;
  r = test::run_tinopt("rasterize '" + xml + "' -o '" + tif + "' --res 2 --bounds=500010,5400020,500050,5400041", tmp);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("20 x 11 raster at 2"), std::string::npos) << r.err;  // 21 m of y: 11 rows
  EXPECT_NE(r.err.find("220 of 220 pixels inside"), std::string::npos) << r.err;
  gdal_register_once();
  {
    std::unique_ptr<GDALDataset> ds(GDALDataset::Open(tif.c_str(), GDAL_OF_RASTER | GDAL_OF_READONLY));
    ASSERT_TRUE(ds);
    double gt[6];
    ds->GetGeoTransform(gt);
    EXPECT_EQ(gt[0], 500010);
    EXPECT_EQ(gt[3], 5400041);
    EXPECT_EQ(ds->GetRasterYSize(), 11);
    // The pixel at column 3, row 4 holds the TIN's z at its centre (which lies inside one triangle).
    float v = 0;
    ASSERT_EQ(ds->GetRasterBand(1)->RasterIO(GF_Read, 3, 4, 1, 1, &v, 1, 1, GDT_Float32, 0, 0, nullptr), CE_None);
    const Tin tin = read_tin(xml);
    double z = NAN;
    ASSERT_EQ(locate(tin, 500010 + 3.5 * 2, 5400041 - 4.5 * 2, z), Where::Inside);
    EXPECT_NEAR(v, z, 1e-3);
  }
  r = test::run_tinopt("rasterize '" + xml + "' -o '" + tif + "' --res 2", tmp);
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("--overwrite"), std::string::npos) << r.err;
  r = test::run_tinopt("rasterize -q '" + xml + "' -o '" + tif + "' --res 1 --overwrite", tmp);
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(r.err.empty()) << r.err;
  r = test::run_tinopt("rasterize '" + xml + "' -o '" + (tmp / "dem.png") + "' --res 1", tmp);
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("GeoTIFF"), std::string::npos) << r.err;
  r = test::run_tinopt("rasterize '" + xml + "' -o '" + (tmp / "big.tif") + "' --res 0.001", tmp);
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("too large"), std::string::npos) << r.err;
  r = test::run_tinopt("rasterize '" + xml + "' -o '" + (tmp / "b.tif") + "' --res 1 --bounds 1,2,3", tmp);
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("xmin,ymin,xmax,ymax"), std::string::npos) << r.err;
  // Nothing left behind by the failures: the two TINs' outputs and the captured streams only.
  for (const auto& e : std::filesystem::directory_iterator(tmp.path)) {
    const std::string name = e.path().filename().string();
    EXPECT_TRUE(name == "road.xml" || name == "dem.tif" || name == "stdout.txt" || name == "stderr.txt") << name;
  }
}

TEST(TinPolygons, OgrLayerWithSlopeAndAspect) {
  test::TempDir tmp;
  // A plane z = x tan 30°: slope 30°, rising to the east, so it descends to the west (aspect 270);
  // its mirror z = -x tan 30° descends to the east (aspect 90).
  const double t30 = std::tan(std::numbers::pi / 6);
  for (const double sign : {1.0, -1.0}) {
    Tin tin = test::random_terrain(60, 4);
    for (Vec3& v : tin.vertices) v.z = sign * v.x * t30;
    tin.crs = "EPSG:25832";
    const std::string path = tmp / (sign > 0 ? "up.gpkg" : "down.gpkg");
    write_tin(tin, path);
    gdal_register_once();
    std::unique_ptr<GDALDataset> ds(GDALDataset::Open(path.c_str(), GDAL_OF_VECTOR | GDAL_OF_READONLY));
    ASSERT_TRUE(ds);
    OGRLayer* layer = ds->GetLayer(0);
    ASSERT_TRUE(layer);
    EXPECT_EQ(layer->GetFeatureCount(), static_cast<GIntBig>(tin.triangles.size()));
    EXPECT_EQ(wkbFlatten(layer->GetGeomType()), wkbPolygon);
    EXPECT_TRUE(wkbHasZ(layer->GetGeomType()));
    ASSERT_TRUE(layer->GetSpatialRef());
    for (auto& f : *layer) {
      EXPECT_NEAR(f->GetFieldAsDouble("SLOPE_DEG"), 30, 1e-9);
      EXPECT_NEAR(f->GetFieldAsDouble("ASPECT_DEG"), sign > 0 ? 270 : 90, 1e-9);
      const OGRPolygon* poly = f->GetGeometryRef()->toPolygon();
      EXPECT_EQ(poly->getExteriorRing()->getNumPoints(), 4);
    }
  }
  EXPECT_THROW(read_tin(tmp / "up.gpkg"), Error);
}

// A comparison's two TINs, sampled on two threads when large, each exactly as sample_grid samples it.
TEST(SampleGrid, PairIsTheTwoSamplesOnOneOrTwoThreads) {
  for (const std::size_t n : {std::size_t{300}, std::size_t{60000}}) {  // 60 k points: > 100 k triangles in all
    const Tin a = test::random_terrain(n, 3), b = test::random_terrain(n, 4);
    Grid g;
    g.x0 = 0.5, g.y0 = 0.25, g.dx = 0.7, g.dy = 0.9, g.nx = 140, g.ny = 110;
    const GridPair p = sample_grids(a, b, g);
    const std::vector<double> za = sample_grid(a, g), zb = sample_grid(b, g);
    ASSERT_EQ(p.a.size(), za.size());
    ASSERT_EQ(p.b.size(), zb.size());
    EXPECT_EQ(0, std::memcmp(p.a.data(), za.data(), za.size() * sizeof(double))) << n;  // NaN outside: bits
    EXPECT_EQ(0, std::memcmp(p.b.data(), zb.data(), zb.size() * sizeof(double))) << n;
    EXPECT_NE(0, std::memcmp(p.a.data(), p.b.data(), za.size() * sizeof(double)));
  }
}

// From a list of the triangles that cover nodes, the same values as from all of them.
TEST(SampleGrid, ListedTrianglesGiveTheSameValues) {
  const Tin tin = test::random_terrain(2000, 5);
  Grid g;
  g.x0 = 20, g.y0 = 30, g.dx = 0.5, g.dy = 0.5, g.nx = 40, g.ny = 30;  // a window of the 100 x 100 TIN
  std::vector<Index> listed;
  for (std::size_t t = 0; t < tin.triangles.size(); ++t) {
    const RowSpan rows = triangle_rows(tin, static_cast<Index>(t), g);
    if (rows.first <= rows.last) listed.push_back(static_cast<Index>(t));
  }
  ASSERT_LT(listed.size(), tin.triangles.size() / 4);
  const std::vector<double> all = sample_grid(tin, g), some = sample_grid(tin, g, listed);
  EXPECT_EQ(0, std::memcmp(all.data(), some.data(), all.size() * sizeof(double)));
  EXPECT_FALSE(std::isnan(some[g.nx * g.ny / 2]));
}
