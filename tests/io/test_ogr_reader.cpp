// Tests of the OGR point-layer reader: Z from the geometry or a field, MultiPoint, refused layers, CRS.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <optional>
#include <string>
#include <vector>

#include <gdal_priv.h>
#include <ogrsf_frmts.h>

#include "crs/crs.h"
#include "core/error.h"
#include "io/ogr_reader.h"
#include "io/point_reader.h"
#include "test_util.h"

namespace {

using ::testing::HasSubstr;
using tinopt::PointCloud;
using tinopt::Vec3;
using tinopt::VectorPointReadOptions;
using tinopt::VectorReadStats;
using tinopt::test::TempDir;

struct Feature {
  Vec3 p;
  std::optional<double> height;  // the "height" field; nullopt = null
};

// A one-layer dataset of points in EPSG:25832 (Z points when z3d), with a Real field "height".
void write_points(const std::string& path, const char* driver, bool z3d, const std::vector<Feature>& features,
                  const char* layer = "pts") {
  GDALAllRegister();
  GDALDriver* drv = GetGDALDriverManager()->GetDriverByName(driver);
  ASSERT_NE(drv, nullptr);
  GDALDataset* ds = drv->Create(path.c_str(), 0, 0, 0, GDT_Unknown, nullptr);
  ASSERT_NE(ds, nullptr);
  OGRSpatialReference srs;
  srs.importFromEPSG(25832);
  OGRLayer* l = ds->CreateLayer(layer, &srs, z3d ? wkbPoint25D : wkbPoint, nullptr);
  ASSERT_NE(l, nullptr);
  OGRFieldDefn field("height", OFTReal);
  ASSERT_EQ(l->CreateField(&field), OGRERR_NONE);
  for (const Feature& f : features) {
    OGRFeature feature(l->GetLayerDefn());
    OGRPoint p = z3d ? OGRPoint(f.p.x, f.p.y, f.p.z) : OGRPoint(f.p.x, f.p.y);
    feature.SetGeometry(&p);
    if (f.height)
      feature.SetField("height", *f.height);
    else
      feature.SetFieldNull(0);
    ASSERT_EQ(l->CreateFeature(&feature), OGRERR_NONE);
  }
  GDALClose(ds);
}

std::string error_of(const std::string& path, const VectorPointReadOptions& o = {}) {
  try {
    tinopt::read_vector_points(path, o);
  } catch (const tinopt::Error& e) {
    return e.what();
  }
  return "(no error)";
}

const std::vector<Feature> kFeatures = {{{500000.5, 5600000.25, 101.5}, 11},
                                        {{500010, 5600003, 102}, 12},
                                        {{500004, 5600011, 103.25}, 13}};

TEST(OgrPoints, ShapefilePointZ) {
  TempDir tmp;
  const std::string path = tmp / "pts.shp";
  write_points(path, "ESRI Shapefile", true, kFeatures);
  VectorReadStats st;
  const PointCloud cloud = tinopt::read_vector_points(path, {}, &st);
  EXPECT_EQ(st.layer, "pts");
  EXPECT_EQ(st.features, 3u);
  ASSERT_EQ(cloud.points.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) EXPECT_EQ(cloud.points[i], kFeatures[i].p);
  EXPECT_THAT(tinopt::crs_name(cloud.crs), HasSubstr("UTM zone 32N"));
}

TEST(OgrPoints, HeightFieldWinsOverGeometryZ) {
  TempDir tmp;
  const std::string path = tmp / "pts.shp";
  write_points(path, "ESRI Shapefile", true, kFeatures);
  VectorPointReadOptions o;
  o.z_field = "height";
  const PointCloud cloud = tinopt::read_vector_points(path, o);
  ASSERT_EQ(cloud.points.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(cloud.points[i].x, kFeatures[i].p.x);
    EXPECT_EQ(cloud.points[i].z, *kFeatures[i].height);
  }
}

TEST(OgrPoints, TwoDPointsNeedAZField) {
  TempDir tmp;
  const std::string path = tmp / "flat.shp";
  write_points(path, "ESRI Shapefile", false, kFeatures);
  EXPECT_EQ(error_of(path), path + ": layer flat has 2D points; give --z-field NAME");
  VectorPointReadOptions o;
  o.z_field = "height";
  const PointCloud cloud = tinopt::read_vector_points(path, o);
  ASSERT_EQ(cloud.points.size(), 3u);
  EXPECT_EQ(cloud.points[2], (Vec3{500004, 5600011, 13}));
  o.z_field = "elev";
  EXPECT_THAT(error_of(path, o), HasSubstr(path + ": layer flat has no field 'elev' (fields: height)"));
}

TEST(OgrPoints, NullHeightsAreDroppedAndCounted) {
  TempDir tmp;
  const std::string path = tmp / "pts.gpkg";
  write_points(path, "GPKG", false, {{{1, 2, 0}, 5}, {{3, 4, 0}, std::nullopt}, {{5, 6, 0}, 7}});
  tinopt::PointReadOptions o;
  o.vector.z_field = "height";
  tinopt::PointReadReport report;
  const PointCloud cloud = tinopt::read_points({path}, o, &report);
  ASSERT_EQ(cloud.points.size(), 2u);
  EXPECT_EQ(cloud.points[1], (Vec3{5, 6, 7}));
  ASSERT_EQ(report.files.size(), 1u);
  EXPECT_EQ(report.files[0].format, "vector");
  EXPECT_EQ(report.files[0].records, 3u);
  EXPECT_EQ(report.files[0].dropped.at("null z"), 1u);
}

TEST(OgrPoints, GeoJsonMultiPointExpandedLonLatOrder) {
  TempDir tmp;
  const std::string path = tmp / "pts.geojson";
  tinopt::test::write_file(path, R"({"type": "FeatureCollection", "features": [
    {"type": "Feature", "properties": {}, "geometry": {"type": "Point", "coordinates": [10.5, 50.25, 100]}},
    {"type": "Feature", "properties": {}, "geometry": {"type": "MultiPoint",
       "coordinates": [[10.75, 50.5, 101], [11, 50.125, 102.5]]}}]})");
  VectorReadStats st;
  const PointCloud cloud = tinopt::read_vector_points(path, {}, &st);
  EXPECT_EQ(st.features, 2u);
  ASSERT_EQ(cloud.points.size(), 3u);
  EXPECT_EQ(cloud.points[0], (Vec3{10.5, 50.25, 100}));  // x = lon whatever EPSG:4326's axis order says
  EXPECT_EQ(cloud.points[1], (Vec3{10.75, 50.5, 101}));
  EXPECT_EQ(cloud.points[2], (Vec3{11, 50.125, 102.5}));
  EXPECT_TRUE(tinopt::crs_is_geographic(cloud.crs));
}

TEST(OgrPoints, LineLayerRefusedWithItsType) {
  TempDir tmp;
  const std::string path = tmp / "lines.geojson";
  tinopt::test::write_file(path, R"({"type": "FeatureCollection", "name": "roads", "features": [
    {"type": "Feature", "properties": {}, "geometry": {"type": "LineString", "coordinates": [[1, 2, 3], [4, 5, 6]]}}]})");
  EXPECT_EQ(error_of(path), path + ": layer roads has 3D Line String geometries, not points");
}

TEST(OgrPoints, MixedLayerRefusedAtTheFeature) {
  TempDir tmp;
  const std::string path = tmp / "mixed.geojson";
  tinopt::test::write_file(path, R"({"type": "FeatureCollection", "name": "mixed", "features": [
    {"type": "Feature", "properties": {}, "geometry": {"type": "Point", "coordinates": [1, 2, 3]}},
    {"type": "Feature", "properties": {}, "geometry": {"type": "Polygon",
       "coordinates": [[[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 0, 0]]]}}]})");
  EXPECT_THAT(error_of(path), HasSubstr(path + ": layer mixed, feature 1 is a 3D Polygon, not a point"));
}

TEST(OgrPoints, FirstPointLayerOfAMultiLayerDataset) {
  TempDir tmp;
  const std::string path = tmp / "two.gpkg";
  GDALAllRegister();
  GDALDataset* ds = GetGDALDriverManager()->GetDriverByName("GPKG")->Create(path.c_str(), 0, 0, 0, GDT_Unknown, nullptr);
  ASSERT_NE(ds, nullptr);
  OGRLayer* lines = ds->CreateLayer("lines", nullptr, wkbLineString25D, nullptr);
  OGRLayer* pts = ds->CreateLayer("spots", nullptr, wkbPoint25D, nullptr);
  {
    OGRFeature f(lines->GetLayerDefn());
    OGRLineString ls;
    ls.addPoint(0, 0, 0);
    ls.addPoint(1, 1, 1);
    f.SetGeometry(&ls);
    ASSERT_EQ(lines->CreateFeature(&f), OGRERR_NONE);
    OGRFeature g(pts->GetLayerDefn());
    OGRPoint p(7, 8, 9);
    g.SetGeometry(&p);
    ASSERT_EQ(pts->CreateFeature(&g), OGRERR_NONE);
  }
  GDALClose(ds);
  const PointCloud cloud = tinopt::read_vector_points(path, {});
  ASSERT_EQ(cloud.points.size(), 1u);
  EXPECT_EQ(cloud.points[0], (Vec3{7, 8, 9}));
  EXPECT_TRUE(cloud.crs.empty()) << tinopt::crs_name(cloud.crs);
  VectorPointReadOptions o;
  o.layer = "lines";
  EXPECT_THAT(error_of(path, o), HasSubstr(path + ": layer lines has 3D Line String geometries, not points"));
  o.layer = "nope";
  EXPECT_THAT(error_of(path, o), HasSubstr(path + ": no layer 'nope' (layers: lines (3D Line String), spots (3D Point))"));
}

TEST(OgrPoints, CsvStillGoesToTheTextReader) {
  TempDir tmp;
  const std::string path = tmp / "pts.csv";
  tinopt::test::write_file(path, "x,y,z\n1,2,3\n4,5,6\n7,9,8\n");
  tinopt::PointReadReport report;
  const PointCloud cloud = tinopt::read_points({path}, {}, &report);
  ASSERT_EQ(cloud.points.size(), 3u);
  EXPECT_EQ(report.files[0].format, "text");
  EXPECT_EQ(cloud.points[2], (Vec3{7, 9, 8}));
}

TEST(OgrPoints, CliTriangulatesAShapefileWithAZField) {
  TempDir tmp;
  const std::string path = tmp / "flat.shp";
  write_points(path, "ESRI Shapefile", false, kFeatures);
  auto r = tinopt::test::run_tinopt("triangulate '" + path + "' -o '" + tmp / "t.ply" + "'", tmp);
  EXPECT_EQ(r.status, 1);
  EXPECT_THAT(r.err, HasSubstr("has 2D points; give --z-field NAME"));
  r = tinopt::test::run_tinopt("triangulate '" + path + "' -o '" + tmp / "t.ply" + "' --z-field height", tmp);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_THAT(r.err, HasSubstr("3 points read"));
}

}  // namespace
