// Breaklines and boundaries from OGR layers: lines and rings, 2D and 3D, the errors and warnings, the CRS.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>

#include "core/error.h"
#include "crs/crs.h"
#include "io/constraint_reader.h"
#include "test_util.h"

namespace tinopt {
namespace {

using ::testing::HasSubstr;

const char* kUtm = R"("crs": {"type": "name", "properties": {"name": "urn:ogc:def:crs:EPSG::25832"}},)";

std::string collection(const std::string& features, const char* crs = kUtm) {
  return std::string(R"({"type": "FeatureCollection", )") + crs + R"( "features": [)" + features + "]}";
}
std::string feature(const std::string& geometry) {
  return R"({"type": "Feature", "properties": {}, "geometry": )" + geometry + "}";
}

std::string error_of(bool boundary, const std::string& path, const std::string& crs = "") {
  try {
    boundary ? read_boundary(path, crs) : read_breaklines(path, crs);
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

TEST(ConstraintReader, Reads3DAnd2DLines) {
  test::TempDir dir;
  const std::string path = dir / "lines.geojson";
  test::write_file(path, collection(
      feature(R"({"type": "LineString", "coordinates": [[500010, 5400010, 101], [500020, 5400030, 102.5]]})") + "," +
      feature(R"({"type": "MultiLineString", "coordinates": [[[500000, 5400000, 1], [500001, 5400000, 2]],
                                                              [[500002, 5400000, 3], [500002, 5400000, 3], [500003, 5400001, 4]]]})")));
  ConstraintFileReport r;
  const std::vector<ConstraintLine> lines = read_breaklines(path, crs_from_user_input("EPSG:25832"), &r);
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_TRUE(lines[0].has_z);
  EXPECT_EQ(lines[0].points[1].z, 102.5);
  EXPECT_EQ(lines[2].points.size(), 2u);  // the repeated point is dropped
  EXPECT_THAT(lines[1].where, HasSubstr("lines.geojson: layer lines, feature 2"));
  EXPECT_EQ(r.features, 2u);
  EXPECT_EQ(r.lines, 3u);
  EXPECT_EQ(r.lines_2d, 0u);
  EXPECT_EQ(r.crs_note, "");  // the same CRS: nothing to transform

  test::write_file(path, collection(feature(R"({"type": "LineString", "coordinates": [[500010, 5400010], [500020, 5400030]]})")));
  const std::vector<ConstraintLine> flat = read_breaklines(path, crs_from_user_input("EPSG:25832"), &r);
  ASSERT_EQ(flat.size(), 1u);
  EXPECT_FALSE(flat[0].has_z);
  EXPECT_EQ(r.lines_2d, 1u);
}

TEST(ConstraintReader, BadInputIsAnErrorOrAWarningNamingTheFeature) {
  test::TempDir dir;
  const std::string path = dir / "bad.geojson";
  test::write_file(path, collection(feature(R"({"type": "Point", "coordinates": [500010, 5400010, 1]})")));
  EXPECT_THAT(error_of(false, path), HasSubstr("bad.geojson: no layer of lines"));
  test::write_file(path, collection(
      feature(R"({"type": "LineString", "coordinates": [[500010, 5400010, 1], [500011, 5400010, 1]]})") + "," +
      feature(R"({"type": "Point", "coordinates": [500010, 5400010, 1]})")));
  EXPECT_THAT(error_of(false, path), HasSubstr("bad.geojson: layer bad, feature 2 is a 3D Point, not one of the lines"));
  test::write_file(path, collection(""));
  EXPECT_THAT(error_of(false, path), HasSubstr("bad.geojson: layer bad holds no usable lines"));
  EXPECT_THAT(error_of(false, dir / "missing.gpkg"), HasSubstr("missing.gpkg: cannot open"));
  // A degenerate line is skipped with a warning; the others are read.
  test::write_file(path, collection(
      feature(R"({"type": "LineString", "coordinates": [[500010, 5400010, 1], [500010, 5400010, 1]]})") + "," +
      feature(R"({"type": "LineString", "coordinates": [[500010, 5400010, 1], [500011, 5400010, 1]]})")));
  ConstraintFileReport r;
  EXPECT_EQ(read_breaklines(path, "", &r).size(), 1u);
  EXPECT_EQ(r.dropped, 1u);
  ASSERT_EQ(r.warnings.size(), 1u);
  EXPECT_THAT(r.warnings[0], HasSubstr("feature 1 has a line of fewer than 2 distinct points"));
}

TEST(ConstraintReader, BoundaryPolygonsGiveTheirRingsAndHoles) {
  test::TempDir dir;
  const std::string path = dir / "area.geojson";
  test::write_file(path, collection(feature(R"({"type": "Polygon", "coordinates": [
      [[500000, 5400000], [500100, 5400000], [500100, 5400100], [500000, 5400100], [500000, 5400000]],
      [[500040, 5400040], [500040, 5400060], [500060, 5400060], [500060, 5400040], [500040, 5400040]]]})")));
  const std::vector<ConstraintLine> rings = read_boundary(path, "");
  ASSERT_EQ(rings.size(), 2u);
  EXPECT_EQ(rings[0].points.size(), 4u);  // closed implicitly: the repeated first point is dropped
  EXPECT_EQ(rings[1].points.size(), 4u);
  EXPECT_FALSE(rings[0].has_z);
  const std::string lines = dir / "l.geojson";
  test::write_file(lines, collection(feature(R"({"type": "LineString", "coordinates": [[500010, 5400010], [500020, 5400030]]})")));
  EXPECT_THAT(error_of(true, lines), HasSubstr("l.geojson: no layer of polygons"));
}

TEST(ConstraintReader, TheLayersCrsIsTransformedToThePoints) {
  test::TempDir dir;
  const std::string path = dir / "ll.geojson";
  // GeoJSON without "crs" is WGS 84 lon/lat (RFC 7946).
  test::write_file(path, collection(feature(R"({"type": "LineString", "coordinates": [[9.0, 48.0, 300], [9.001, 48.001, 301]]})"), ""));
  ConstraintFileReport r;
  const std::vector<ConstraintLine> lines = read_breaklines(path, crs_from_user_input("EPSG:32632"), &r);
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_NEAR(lines[0].points[0].x, 500000, 1);  // 9 deg E is the central meridian of UTM 32
  EXPECT_NEAR(lines[0].points[0].y, 5316500, 2000);
  EXPECT_THAT(r.crs_note, HasSubstr("transformed from"));
}

}  // namespace
}  // namespace tinopt
