// Outputs respect voids (issue 12): with a boundary polygon that has a hole, no TIN polygon (GeoPackage,
// shapefile), no contour (shapefile, GeoPackage) and no raster pixel lies in the hole or outside the ring.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include <gdal_priv.h>
#include <ogrsf_frmts.h>

#include "test_util.h"

namespace tinopt {
namespace {

const std::string kRoad = std::string(TINOPT_SOURCE_DIR) + "/testdata/road.xyz";
constexpr double kX0 = 500000, kY0 = 5400000;  // the road testdata's lower-left corner

// The site: [10, 190]² less the hole [60, 130] × [70, 120] (local metres).
bool in_hole(double x, double y, double margin) {
  return x > kX0 + 60 + margin && x < kX0 + 130 - margin && y > kY0 + 70 + margin && y < kY0 + 120 - margin;
}
bool outside(double x, double y, double margin) {
  return x < kX0 + 10 - margin || x > kX0 + 190 + margin || y < kY0 + 10 - margin || y > kY0 + 190 + margin;
}

std::string site_geojson() {
  char ring[512];
  std::snprintf(ring, sizeof ring,
                "[[%.1f, %.1f], [%.1f, %.1f], [%.1f, %.1f], [%.1f, %.1f]], [[%.1f, %.1f], [%.1f, %.1f], [%.1f, %.1f], [%.1f, %.1f]]",
                kX0 + 10, kY0 + 10, kX0 + 190, kY0 + 10, kX0 + 190, kY0 + 190, kX0 + 10, kY0 + 190,  //
                kX0 + 60, kY0 + 70, kX0 + 60, kY0 + 120, kX0 + 130, kY0 + 120, kX0 + 130, kY0 + 70);
  return std::string(R"({"type": "FeatureCollection", "features": [{"type": "Feature", "properties": {}, )"
                     R"("geometry": {"type": "Polygon", "coordinates": [)") + ring + "]}}]}";
}

// The features of a file's first layer as points: each polygon's centroid (`centroids`), or each line's
// vertices and segment midpoints (a line that crossed the hole would have a midpoint inside it).
struct Read {
  std::vector<OGRPoint> points;
  std::size_t features = 0;
};
Read read_layer(const std::string& path, bool centroids) {
  GDALAllRegister();
  Read out;
  GDALDataset* ds = static_cast<GDALDataset*>(GDALOpenEx(path.c_str(), GDAL_OF_VECTOR, nullptr, nullptr, nullptr));
  EXPECT_NE(ds, nullptr) << path;
  if (!ds) return out;
  OGRLayer* layer = ds->GetLayer(0);
  for (auto& f : *layer) {
    ++out.features;
    const OGRGeometry* g = f->GetGeometryRef();
    if (centroids) {
      OGRPoint c;
      g->Centroid(&c);
      out.points.push_back(c);
      continue;
    }
    const OGRSimpleCurve* line = g->toSimpleCurve();
    for (int i = 0; i < line->getNumPoints(); ++i) {
      out.points.emplace_back(line->getX(i), line->getY(i));
      if (i > 0) out.points.emplace_back(0.5 * (line->getX(i) + line->getX(i - 1)), 0.5 * (line->getY(i) + line->getY(i - 1)));
    }
  }
  GDALClose(ds);
  return out;
}

void expect_none_in_the_void(const Read& r, const std::string& what) {
  EXPECT_GT(r.features, 0u) << what;
  std::size_t bad = 0;
  for (const OGRPoint& p : r.points) bad += in_hole(p.getX(), p.getY(), 1e-6) || outside(p.getX(), p.getY(), 1e-6);
  EXPECT_EQ(bad, 0u) << what << ": " << bad << " of " << r.points.size() << " points in the hole or outside";
}

TEST(Voids, TinPolygonsContoursAndRastersLeaveTheHoleEmpty) {
  test::TempDir tmp;
  test::write_file(tmp / "site.geojson", site_geojson());
  const std::string site = "' --boundary '" + (tmp / "site.geojson") + "'";
  test::RunResult r = test::run_tinopt("run '" + kRoad + site + " -o '" + (tmp / "out") +
                                           "' --tin-format gpkg --contour-format shp -i 0.5 --no-html --chains 1 -q", tmp);
  ASSERT_EQ(r.status, 0) << r.err;
  for (const char* tin : {"delaunay", "optimized"}) {
    expect_none_in_the_void(read_layer(tmp / ("out/" + std::string(tin) + ".gpkg"), true), tin);
    expect_none_in_the_void(read_layer(tmp / ("out/contours-" + std::string(tin) + ".shp"), false), tin);
  }
  r = test::run_tinopt("triangulate '" + kRoad + site + " -o '" + (tmp / "tin.ply") + "' -q", tmp);
  ASSERT_EQ(r.status, 0) << r.err;
  r = test::run_tinopt("contour '" + (tmp / "tin.ply") + "' -i 0.5 -o '" + (tmp / "c.gpkg") + "' -q", tmp);
  ASSERT_EQ(r.status, 0) << r.err;
  expect_none_in_the_void(read_layer(tmp / "c.gpkg", false), "contour c.gpkg");
  // Shapefile TIN polygons from the single-purpose command too.
  r = test::run_tinopt("triangulate '" + kRoad + site + " -o '" + (tmp / "tin.shp") + "' -q", tmp);
  ASSERT_EQ(r.status, 0) << r.err;
  expect_none_in_the_void(read_layer(tmp / "tin.shp", true), "tin.shp");

  r = test::run_tinopt("rasterize '" + (tmp / "tin.ply") + "' --res 1 -o '" + (tmp / "dem.tif") + "' -q", tmp);
  ASSERT_EQ(r.status, 0) << r.err;
  GDALDataset* ds = static_cast<GDALDataset*>(GDALOpen((tmp / "dem.tif").c_str(), GA_ReadOnly));
  ASSERT_NE(ds, nullptr);
  double gt[6];
  ASSERT_EQ(ds->GetGeoTransform(gt), CE_None);
  GDALRasterBand* band = ds->GetRasterBand(1);
  int has_nodata = 0;
  const double nodata = band->GetNoDataValue(&has_nodata);
  ASSERT_TRUE(has_nodata);
  const int w = ds->GetRasterXSize(), h = ds->GetRasterYSize();
  std::vector<float> px(static_cast<std::size_t>(w) * h);
  ASSERT_EQ(band->RasterIO(GF_Read, 0, 0, w, h, px.data(), w, h, GDT_Float32, 0, 0), CE_None);
  std::size_t in_void = 0, valued = 0, void_pixels = 0;
  for (int row = 0; row < h; ++row)
    for (int col = 0; col < w; ++col) {
      const double x = gt[0] + (col + 0.5) * gt[1], y = gt[3] + (row + 0.5) * gt[5];
      const bool value = px[static_cast<std::size_t>(row) * w + col] != static_cast<float>(nodata);
      valued += value;
      if (in_hole(x, y, 1e-6) || outside(x, y, 1e-6)) ++void_pixels, in_void += value;
    }
  GDALClose(ds);
  EXPECT_GT(void_pixels, 60u * 40);  // the hole alone holds 70 × 50 pixel centres
  EXPECT_EQ(valued, 180u * 180 - 70u * 50);  // and every pixel centre of the site has its height
  EXPECT_EQ(in_void, 0u);
}

}  // namespace
}  // namespace tinopt
