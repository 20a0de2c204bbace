// Tests of the GDAL raster reader: pixel centres, nodata, stride, bands, scale/offset, CRS, ASCII grids.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <gdal_priv.h>
#include <ogr_spatialref.h>

#include "crs/crs.h"
#include "core/error.h"
#include "io/point_reader.h"
#include "io/raster_reader.h"
#include "test_util.h"

namespace {

using ::testing::HasSubstr;
using tinopt::PointCloud;
using tinopt::RasterReadOptions;
using tinopt::RasterReadStats;
using tinopt::Vec3;
using tinopt::test::TempDir;

constexpr double kNodata = -9999;
const double kNaN = std::numeric_limits<double>::quiet_NaN();

// value(band, row, col); returns kNodata / NaN for the holes.
using ValueFn = double (*)(int band, int row, int col);

double pattern(int band, int r, int c) {
  if (band == 1 && r == 1 && c == 2) return kNodata;
  if (band == 1 && r == 3 && c == 0) return kNaN;
  return band * 1000 + r * 10 + c;
}

// Writes a Float32 GeoTIFF with the given geotransform, EPSG:25832, nodata -9999 on every band.
void write_geotiff(const std::string& path, int w, int h, int bands, const double gt[6], ValueFn value,
                   double scale = 1, double offset = 0) {
  GDALAllRegister();
  GDALDriver* drv = GetGDALDriverManager()->GetDriverByName("GTiff");
  ASSERT_NE(drv, nullptr);
  GDALDataset* ds = drv->Create(path.c_str(), w, h, bands, GDT_Float32, nullptr);
  ASSERT_NE(ds, nullptr);
  ds->SetGeoTransform(const_cast<double*>(gt));
  OGRSpatialReference srs;
  srs.importFromEPSG(25832);
  ds->SetSpatialRef(&srs);
  std::vector<float> row(w);
  for (int b = 1; b <= bands; ++b) {
    GDALRasterBand* band = ds->GetRasterBand(b);
    band->SetNoDataValue(kNodata);
    if (scale != 1) band->SetScale(scale);
    if (offset != 0) band->SetOffset(offset);
    for (int r = 0; r < h; ++r) {
      for (int c = 0; c < w; ++c) row[c] = static_cast<float>(value(b, r, c));
      ASSERT_EQ(band->RasterIO(GF_Write, 0, r, w, 1, row.data(), w, 1, GDT_Float32, 0, 0), CE_None);
    }
  }
  GDALClose(ds);
}

const double kGt[6] = {500000, 10, 0, 5600000, 0, -10};

TEST(RasterPoints, EveryValidPixelCentreWithExactCoordinates) {
  TempDir tmp;
  const std::string path = tmp / "dem.tif";
  write_geotiff(path, 5, 4, 2, kGt, pattern);
  RasterReadStats st;
  const PointCloud cloud = tinopt::read_raster_points(path, {}, &st);
  EXPECT_EQ(st.width, 5);
  EXPECT_EQ(st.height, 4);
  EXPECT_EQ(st.pixels, 20u);
  EXPECT_EQ(st.nodata, 2u);  // the -9999 and the NaN
  ASSERT_EQ(cloud.points.size(), 18u);
  std::size_t i = 0;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 5; ++c) {
      if (std::isnan(pattern(1, r, c)) || pattern(1, r, c) == kNodata) continue;
      const Vec3& p = cloud.points[i++];
      EXPECT_EQ(p.x, 500000 + (c + 0.5) * 10) << r << "," << c;
      EXPECT_EQ(p.y, 5600000 - (r + 0.5) * 10) << r << "," << c;
      EXPECT_EQ(p.z, 1000 + r * 10 + c);
    }
}

TEST(RasterPoints, CarriesTheDatasetCrs) {
  TempDir tmp;
  const std::string path = tmp / "dem.tif";
  write_geotiff(path, 3, 3, 1, kGt, pattern);
  const PointCloud cloud = tinopt::read_raster_points(path, {});
  ASSERT_FALSE(cloud.crs.empty());
  EXPECT_FALSE(tinopt::crs_is_geographic(cloud.crs));
  EXPECT_THAT(tinopt::crs_name(cloud.crs), HasSubstr("UTM zone 32N"));
  EXPECT_EQ(tinopt::crs_linear_unit_metres(cloud.crs), 1.0);
}

TEST(RasterPoints, StrideKeepsEveryKthPixelBothWays) {
  TempDir tmp;
  const std::string path = tmp / "dem.tif";
  write_geotiff(path, 5, 4, 1, kGt, [](int, int r, int c) { return r * 10.0 + c; });
  RasterReadOptions o;
  o.stride = 2;
  RasterReadStats st;
  const PointCloud cloud = tinopt::read_raster_points(path, o, &st);
  EXPECT_EQ(st.pixels, 6u);  // columns 0 2 4, rows 0 2
  ASSERT_EQ(cloud.points.size(), 6u);
  std::size_t i = 0;
  for (int r : {0, 2})
    for (int c : {0, 2, 4}) {
      EXPECT_EQ(cloud.points[i].x, 500000 + (c + 0.5) * 10);
      EXPECT_EQ(cloud.points[i].y, 5600000 - (r + 0.5) * 10);
      EXPECT_EQ(cloud.points[i].z, r * 10.0 + c);
      ++i;
    }
}

TEST(RasterPoints, BandTwoAndAMissingBand) {
  TempDir tmp;
  const std::string path = tmp / "dem.tif";
  write_geotiff(path, 5, 4, 2, kGt, pattern);
  RasterReadOptions o;
  o.band = 2;
  RasterReadStats st;
  const PointCloud cloud = tinopt::read_raster_points(path, o, &st);
  EXPECT_EQ(st.nodata, 0u);  // the holes are in band 1 only
  ASSERT_EQ(cloud.points.size(), 20u);
  EXPECT_EQ(cloud.points[7].z, 2000 + 1 * 10 + 2);
  o.band = 3;
  try {
    tinopt::read_raster_points(path, o);
    FAIL() << "band 3 was accepted";
  } catch (const tinopt::Error& e) {
    EXPECT_THAT(e.what(), HasSubstr(path));
    EXPECT_THAT(e.what(), HasSubstr("no band 3"));
    EXPECT_THAT(e.what(), HasSubstr("2 bands"));
  }
}

TEST(RasterPoints, RotatedGeotransform) {
  TempDir tmp;
  const std::string path = tmp / "rot.tif";
  const double gt[6] = {1000, 2, 0.5, 2000, 0.25, -3};
  write_geotiff(path, 4, 3, 1, gt, [](int, int r, int c) { return r * 4.0 + c; });
  const PointCloud cloud = tinopt::read_raster_points(path, {});
  ASSERT_EQ(cloud.points.size(), 12u);
  for (const Vec3& p : cloud.points) {
    const int r = static_cast<int>(p.z) / 4, c = static_cast<int>(p.z) % 4;
    EXPECT_DOUBLE_EQ(p.x, 1000 + (c + 0.5) * 2 + (r + 0.5) * 0.5);
    EXPECT_DOUBLE_EQ(p.y, 2000 + (c + 0.5) * 0.25 - (r + 0.5) * 3);
  }
}

TEST(RasterPoints, ScaleAndOffsetApplied) {
  TempDir tmp;
  const std::string path = tmp / "scaled.tif";
  write_geotiff(path, 3, 2, 1, kGt, [](int, int r, int c) { return r * 3.0 + c; }, 0.5, 100);
  const PointCloud cloud = tinopt::read_raster_points(path, {});
  ASSERT_EQ(cloud.points.size(), 6u);
  for (std::size_t i = 0; i < 6; ++i) EXPECT_EQ(cloud.points[i].z, static_cast<double>(i) * 0.5 + 100);
}

TEST(RasterPoints, ManyChunksOfRowsCoverTheRaster) {
  // 2100 columns: about 500 rows per read, so three chunks, the last a short one.
  TempDir tmp;
  const std::string path = tmp / "big.tif";
  const int w = 2100, h = 1003;
  write_geotiff(path, w, h, 1, kGt, [](int, int r, int c) { return (r + c) % 97 == 0 ? kNodata : r % 50 + c % 7; });
  RasterReadStats st;
  const PointCloud cloud = tinopt::read_raster_points(path, {}, &st);
  std::size_t holes = 0;
  double sum = 0;
  for (int r = 0; r < h; ++r)
    for (int c = 0; c < w; ++c) {
      if ((r + c) % 97 == 0)
        ++holes;
      else
        sum += r % 50 + c % 7;
    }
  EXPECT_EQ(st.pixels, static_cast<std::size_t>(w) * h);
  EXPECT_EQ(st.nodata, holes);
  ASSERT_EQ(cloud.points.size(), static_cast<std::size_t>(w) * h - holes);
  double got = 0;
  for (const Vec3& p : cloud.points) got += p.z;
  EXPECT_EQ(got, sum);
  EXPECT_EQ(cloud.points.back().y, 5600000 - (h - 0.5) * 10);
}

TEST(RasterPoints, AsciiGridWrittenAsText) {
  TempDir tmp;
  const std::string path = tmp / "dem.asc";
  tinopt::test::write_file(path,
                           "ncols 3\nnrows 2\nxllcorner 100\nyllcorner 200\ncellsize 5\nNODATA_value -9999\n"
                           "1 2 3\n4 -9999 6\n");
  tinopt::PointReadReport report;
  tinopt::PointReadOptions options;
  options.raster.outline = false;  // its two triangles touch at one pixel: the outline would drop one
  const PointCloud cloud = tinopt::read_points({path}, options, &report);
  ASSERT_EQ(report.files.size(), 1u);
  EXPECT_EQ(report.files[0].format, "raster");
  EXPECT_EQ(report.files[0].records, 6u);
  EXPECT_EQ(report.files[0].dropped.at("nodata"), 1u);
  ASSERT_EQ(cloud.points.size(), 5u);
  // The first text row is the top (north) row.
  EXPECT_EQ(cloud.points[0], (Vec3{102.5, 207.5, 1}));
  EXPECT_EQ(cloud.points[2], (Vec3{112.5, 207.5, 3}));
  EXPECT_EQ(cloud.points[3], (Vec3{102.5, 202.5, 4}));
  EXPECT_EQ(cloud.points[4], (Vec3{112.5, 202.5, 6}));
}

TEST(RasterPoints, OutlineRingsOfPixelCentresAndIsolatedPixelsDropped) {
  TempDir tmp;
  const std::string path = tmp / "dem.asc";
  tinopt::test::write_file(path,
                           "ncols 4\nnrows 3\nxllcorner 100\nyllcorner 200\ncellsize 5\nNODATA_value -9999\n"
                           "1 2 -9999 9\n4 5 -9999 -9999\n7 8 -9999 -9999\n");
  tinopt::PointReadReport report;
  const PointCloud cloud = tinopt::read_points({path}, {}, &report);
  EXPECT_EQ(report.files[0].dropped.at("isolated"), 1u);  // the 9, alone in its corner
  ASSERT_EQ(cloud.points.size(), 6u);
  ASSERT_EQ(cloud.outline.size(), 1u);
  EXPECT_EQ(cloud.outline[0].points.size(), 6u);  // every pixel centre of the 2 x 3 block is on its border
  EXPECT_EQ(cloud.outline[0].points[0], (Vec3{102.5, 212.5, 1}));  // starts at the first pixel
  EXPECT_TRUE(cloud.outline[0].has_z);
  tinopt::PointReadOptions hull;
  hull.raster.outline = false;
  EXPECT_TRUE(tinopt::read_points({path}, hull).outline.empty());
}

TEST(RasterPoints, CrsOverrideReplacesTheFiles) {
  TempDir tmp;
  const std::string path = tmp / "dem.tif";
  write_geotiff(path, 3, 3, 1, kGt, pattern);
  tinopt::PointReadOptions o;
  o.crs = "EPSG:25833";
  const PointCloud cloud = tinopt::read_points({path}, o);
  EXPECT_THAT(tinopt::crs_name(cloud.crs), HasSubstr("UTM zone 33N"));
}

TEST(RasterPoints, UnreadableFileNamed) {
  TempDir tmp;
  const std::string path = tmp / "junk.tif";
  tinopt::test::write_file(path, "not a tiff");
  try {
    tinopt::read_raster_points(path, {});
    FAIL();
  } catch (const tinopt::Error& e) {
    EXPECT_THAT(e.what(), HasSubstr(path + ": cannot open as a raster"));
  }
}

TEST(RasterPoints, CliTriangulatesARasterWithStride) {
  TempDir tmp;
  const std::string path = tmp / "dem.tif";
  write_geotiff(path, 5, 4, 2, kGt, pattern);
  auto r = tinopt::test::run_tinopt("triangulate '" + path + "' -o '" + tmp / "a.ply" + "' --stride 2", tmp);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_THAT(r.err, HasSubstr("6 points read"));
  r = tinopt::test::run_tinopt("triangulate '" + path + "' -o '" + tmp / "b.ply" + "' --band 3", tmp);
  EXPECT_EQ(r.status, 1);
  EXPECT_THAT(r.err, HasSubstr(path + ": no band 3"));
}

}  // namespace
