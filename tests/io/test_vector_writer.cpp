// OGR output of contours and TIN triangles: every format read back with OGR; atomic, sidecar-aware writes.
#include <gtest/gtest.h>

#include <ogrsf_frmts.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <memory>
#include <set>

#include "contour/contour.h"
#include "crs/crs.h"
#include "triangulate/delaunay.h"
#include "core/error.h"
#include "crs/gdal_util.h"
#include "test_util.h"
#include "io/output_dir.h"
#include "io/vector_writer.h"

namespace fs = std::filesystem;

namespace tinopt {
namespace {

struct Closer {
  void operator()(GDALDataset* d) const { GDALClose(d); }
};
using DatasetPtr = std::unique_ptr<GDALDataset, Closer>;

DatasetPtr open_vector(const std::string& path) {
  gdal_register_once();
  return DatasetPtr(static_cast<GDALDataset*>(GDALOpenEx(path.c_str(), GDAL_OF_VECTOR, nullptr, nullptr, nullptr)));
}

std::set<std::string> files_in(const fs::path& dir) {
  std::set<std::string> out;
  for (const auto& e : fs::directory_iterator(dir)) out.insert(e.path().filename().string());
  return out;
}

// A cone-shaped hill over random points: closed rings at every level, open lines near the edges.
Tin hill_tin() {
  std::vector<Vec3> p = test::random_points(1500, 4);
  for (Vec3& q : p) q.z = 20 - 0.3 * std::hypot(q.x - 40, q.y - 50);
  return triangulate(p).tin;
}

std::vector<ContourLine> hill_contours(std::vector<double>* levels_out = nullptr) {
  const Tin tin = hill_tin();
  double lo = INFINITY, hi = -INFINITY;
  for (const Vec3& v : tin.vertices) lo = std::min(lo, v.z), hi = std::max(hi, v.z);
  ContourLevels spec;
  spec.interval = 1;
  const std::vector<double> levels = contour_levels(lo, hi, spec);
  if (levels_out) *levels_out = levels;
  return contour(tin, levels);
}

const std::string kCrs = "EPSG:25832";

struct Format {
  const char* file;
  bool has_fields;
  bool has_crs;
};

class VectorWriterFormats : public ::testing::TestWithParam<Format> {};

TEST_P(VectorWriterFormats, ContoursReadBackWithOgr) {
  const Format f = GetParam();
  test::TempDir tmp;
  std::vector<double> levels;
  const std::vector<ContourLine> lines = hill_contours(&levels);
  ASSERT_GT(lines.size(), 5u);
  for (const bool three_d : {false, true}) {
    const std::string path = tmp / (std::string(three_d ? "z_" : "") + f.file);
    ContourWriteOptions o;
    o.vector.crs = crs_from_user_input(kCrs);
    o.three_d = three_d;
    o.index_every = 5;
    o.first_level_number = contour_level_number(levels.front(), [] {
      ContourLevels s;
      s.interval = 1;
      return s;
    }());
    write_contours(lines, path, o);
    DatasetPtr ds = open_vector(path);
    ASSERT_TRUE(ds) << path;
    ASSERT_EQ(ds->GetLayerCount(), 1);
    OGRLayer* layer = ds->GetLayer(0);
    if (std::string(f.file).find(".dxf") == std::string::npos) {
      EXPECT_EQ(std::string(layer->GetName()), fs::path(path).stem().string());
    }
    EXPECT_EQ(layer->GetFeatureCount(), static_cast<GIntBig>(lines.size()));
    if (f.has_crs) {
      const OGRSpatialReference* srs = layer->GetSpatialRef();
      ASSERT_TRUE(srs) << path;
      OGRSpatialReference want;
      want.SetFromUserInput(kCrs.c_str());
      EXPECT_TRUE(srs->IsSame(&want)) << path;
    }
    std::size_t i = 0;
    std::set<std::size_t> ids;
    layer->ResetReading();
    for (auto& feat : *layer) {
      ASSERT_LT(i, lines.size());
      // FlatGeobuf stores features in the order of its spatial index; the others keep the order.
      const bool fgb = std::string(f.file).find(".fgb") != std::string::npos;
      const std::size_t id = f.has_fields ? static_cast<std::size_t>(feat->GetFieldAsInteger64("ID")) : i;
      ASSERT_LT(id, lines.size());
      if (!fgb) {
        EXPECT_EQ(id, i);
      }
      EXPECT_TRUE(ids.insert(id).second);
      const ContourLine& l = lines[id];
      const OGRGeometry* g = feat->GetGeometryRef();
      ASSERT_TRUE(g);
      EXPECT_EQ(wkbFlatten(g->getGeometryType()), wkbLineString) << path;
      const bool z = three_d || !f.has_fields;  // DXF always carries Z
      EXPECT_EQ(OGR_GT_HasZ(g->getGeometryType()) != 0, z) << path;
      const OGRLineString* ls = g->toLineString();
      ASSERT_EQ(ls->getNumPoints(), static_cast<int>(l.points.size()));
      EXPECT_NEAR(ls->getX(0), l.points[0].x, 1e-6);
      EXPECT_NEAR(ls->getY(0), l.points[0].y, 1e-6);
      if (z) {
        EXPECT_NEAR(ls->getZ(0), l.level, 1e-9);
      }
      if (f.has_fields) {
        EXPECT_NEAR(feat->GetFieldAsDouble("ELEV"), l.level, 1e-9);
        // Level numbers k = level with offset 0, interval 1: INDEX on multiples of 5.
        EXPECT_EQ(feat->GetFieldAsInteger("INDEX"), std::llround(l.level) % 5 == 0 ? 1 : 0) << l.level;
      }
      ++i;
    }
    EXPECT_EQ(i, lines.size());
  }
  // Nothing but the outputs (and their sidecars) is left in the folder.
  for (const std::string& name : files_in(tmp.path)) EXPECT_NE(name[0], '.') << name;
}

INSTANTIATE_TEST_SUITE_P(All, VectorWriterFormats,
                         ::testing::Values(Format{"c.shp", true, true}, Format{"c.gpkg", true, true},
                                           Format{"c.geojson", true, true}, Format{"c.fgb", true, true},
                                           Format{"c.dxf", false, false}, Format{"c.csv", true, false}),
                         [](const auto& info) {
                           std::string s = fs::path(info.param.file).extension().string().substr(1);
                           return s;
                         });

TEST(VectorWriter, DriverFromExtensionOrName) {
  EXPECT_EQ(vector_driver_for("a/b.SHP"), "ESRI Shapefile");
  EXPECT_EQ(vector_driver_for("b.gpkg"), "GPKG");
  EXPECT_EQ(vector_driver_for("b.json"), "GeoJSON");
  EXPECT_EQ(vector_driver_for("b.fgb"), "FlatGeobuf");
  EXPECT_EQ(vector_driver_for("b.dxf"), "DXF");
  EXPECT_EQ(vector_driver_for("b.csv"), "CSV");
  EXPECT_EQ(vector_driver_for("b.dat", "geopackage"), "GPKG");
  EXPECT_THROW(vector_driver_for("b.xyz"), Error);
  EXPECT_THROW(vector_driver_for("b.shp", "KML"), Error);
  EXPECT_THROW(vector_driver_for("b", "ESRI Shapefile"), Error);  // would become a folder
}

TEST(VectorWriter, ShapefileSidecarsAndOverwrite) {
  test::TempDir tmp;
  const std::vector<ContourLine> lines = hill_contours();
  ContourWriteOptions o;
  o.vector.crs = crs_from_user_input(kCrs);
  const std::string path = tmp / "c.shp";
  write_contours(lines, path, o);
  EXPECT_TRUE(fs::exists(tmp / "c.prj"));
  EXPECT_TRUE(fs::exists(tmp / "c.dbf"));
  EXPECT_TRUE(fs::exists(tmp / "c.shx"));
  // Refused when the .shp or only one of its sidecars exists.
  EXPECT_THROW(write_contours(lines, path, o), Error);
  fs::remove(path);
  EXPECT_THROW(write_contours(lines, path, o), Error);  // the .dbf is still there
  EXPECT_THROW(check_vector_output(path, o.vector), Error);
  // Overwrite without a CRS: the stale .prj goes, so the new file is not read with the old CRS.
  o.vector.overwrite = true;
  o.vector.crs = "";
  write_contours(std::vector<ContourLine>(lines.begin(), lines.begin() + 3), path, o);
  EXPECT_FALSE(fs::exists(tmp / "c.prj"));
  DatasetPtr ds = open_vector(path);
  ASSERT_TRUE(ds);
  EXPECT_EQ(ds->GetLayer(0)->GetFeatureCount(), 3);
  EXPECT_EQ(ds->GetLayer(0)->GetSpatialRef(), nullptr);
  for (const std::string& name : files_in(tmp.path)) EXPECT_NE(name[0], '.') << name;
}

// --overwrite of a shapefile: a rename failing at any step leaves the whole old set (with its .prj), never a mix.
TEST(VectorWriter, ShapefileOverwriteFailingMidwayKeepsTheOldSet) {
  const std::vector<ContourLine> lines = hill_contours();
  bool replaced = false;
  for (int fail_at = 1; fail_at <= 12 && !replaced; ++fail_at) {
    test::TempDir tmp;
    const std::string path = tmp / "c.shp";
    ContourWriteOptions o;
    o.vector.crs = crs_from_user_input(kCrs);
    write_contours(lines, path, o);
    std::map<std::string, std::string> old;
    for (const std::string& name : files_in(tmp.path)) old[name] = test::read_file(tmp / name);
    o.vector.overwrite = true;
    o.vector.crs = "";
    fail_swap_rename_for_testing(fail_at);
    try {
      write_contours(std::vector<ContourLine>(lines.begin(), lines.begin() + 3), path, o);
      replaced = true;
      EXPECT_FALSE(fs::exists(tmp / "c.prj"));
      EXPECT_EQ(open_vector(path)->GetLayer(0)->GetFeatureCount(), 3);
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("c."), std::string::npos) << e.what();
      std::map<std::string, std::string> now;
      for (const std::string& name : files_in(tmp.path)) now[name] = test::read_file(tmp / name);
      EXPECT_TRUE(now == old) << "a mix after failing at rename " << fail_at;
    }
    fail_swap_rename_for_testing(0);
  }
  EXPECT_TRUE(replaced);
}

TEST(VectorWriter, ErrorLeavesNothingBehind) {
  test::TempDir tmp;
  const std::vector<ContourLine> lines = hill_contours();
  ContourWriteOptions o;
  o.elev_field = "ID";  // the ID field exists already: fails after the dataset was created
  EXPECT_THROW(write_contours(lines, tmp / "c.gpkg", o), Error);
  EXPECT_TRUE(files_in(tmp.path).empty());
  o.elev_field = "ELEV";
  o.vector.crs = "not a crs";
  EXPECT_THROW(write_contours(lines, tmp / "c.gpkg", o), Error);
  EXPECT_TRUE(files_in(tmp.path).empty());
  EXPECT_THROW(write_contours(lines, tmp / "missing/c.gpkg", ContourWriteOptions{}), Error);
}

TEST(VectorWriter, TinPolygonsSlopeAndAspect) {
  // The plane z = a x + b y + c: every triangle has slope atan |(a, b)| and faces downhill (-a, -b).
  const double a = 0.2, b = -0.35;
  std::vector<Vec3> p = test::random_points(300, 8);
  for (Vec3& q : p) q.z = a * q.x + b * q.y + 7;
  Tin tin = triangulate(p).tin;
  // And one flat triangle far away, not connected: slope 0, aspect -1.
  const Index n = static_cast<Index>(tin.vertices.size());
  tin.vertices.push_back({500, 500, 3});
  tin.vertices.push_back({510, 500, 3});
  tin.vertices.push_back({500, 510, 3});
  tin.triangles.push_back({n, n + 1, n + 2});
  tin.neighbours.push_back({kNone, kNone, kNone});
  const double slope = std::atan(std::hypot(a, b)) * 180 / M_PI;
  double aspect = std::atan2(-a, -b) * 180 / M_PI;
  if (aspect < 0) aspect += 360;
  test::TempDir tmp;
  for (const char* name : {"t.gpkg", "t.shp", "t.fgb"}) {
    const std::string path = tmp / name;
    write_tin_polygons(tin, path, {.driver = "", .crs = crs_from_user_input(kCrs), .overwrite = false});
    DatasetPtr ds = open_vector(path);
    ASSERT_TRUE(ds) << path;
    OGRLayer* layer = ds->GetLayer(0);
    ASSERT_EQ(layer->GetFeatureCount(), static_cast<GIntBig>(tin.triangles.size()));
    ASSERT_TRUE(layer->GetSpatialRef());
    // FlatGeobuf stores features in the order of its spatial index: find each triangle by its corners.
    std::map<std::set<std::tuple<double, double, double>>, std::size_t> by_corners;
    for (std::size_t k = 0; k < tin.triangles.size(); ++k) {
      std::set<std::tuple<double, double, double>> c;
      for (Index v : tin.triangles[k]) c.insert({tin.vertices[v].x, tin.vertices[v].y, tin.vertices[v].z});
      by_corners[c] = k;
    }
    std::set<std::size_t> seen;
    for (auto& feat : *layer) {
      const OGRGeometry* g = feat->GetGeometryRef();
      ASSERT_TRUE(g);
      EXPECT_EQ(wkbFlatten(g->getGeometryType()), wkbPolygon);
      EXPECT_TRUE(OGR_GT_HasZ(g->getGeometryType()));
      const OGRLinearRing* ring = g->toPolygon()->getExteriorRing();
      ASSERT_EQ(ring->getNumPoints(), 4);
      EXPECT_EQ(ring->getX(0), ring->getX(3));
      std::set<std::tuple<double, double, double>> corners;
      for (int i = 0; i < 3; ++i) corners.insert({ring->getX(i), ring->getY(i), ring->getZ(i)});
      ASSERT_TRUE(by_corners.count(corners)) << name;
      const std::size_t t = by_corners[corners];
      EXPECT_TRUE(seen.insert(t).second);
      // GeoPackage keeps the ring as written (the shapefile format stores outer rings clockwise).
      if (std::string(name) == "t.gpkg") {
        EXPECT_FALSE(ring->isClockwise());
      }
      if (t + 1 < tin.triangles.size()) {
        EXPECT_NEAR(feat->GetFieldAsDouble("SLOPE_DEG"), slope, 1e-6);
        EXPECT_NEAR(feat->GetFieldAsDouble("ASPECT_DEG"), aspect, 1e-6);
      } else {
        EXPECT_EQ(feat->GetFieldAsDouble("SLOPE_DEG"), 0);
        EXPECT_EQ(feat->GetFieldAsDouble("ASPECT_DEG"), -1);
      }
    }
    EXPECT_EQ(seen.size(), tin.triangles.size());
  }
  for (const std::string& name : files_in(tmp.path)) EXPECT_NE(name[0], '.') << name;
}

TEST(VectorWriter, AspectPointsDownhillClockwiseFromNorth) {
  // Four planes falling to the north, east, south, west: aspects 0, 90, 180, 270.
  const std::pair<Vec3, double> cases[] = {{{0, -1, 0}, 0}, {{-1, 0, 0}, 90}, {{0, 1, 0}, 180}, {{1, 0, 0}, 270}};
  test::TempDir tmp;
  int i = 0;
  for (const auto& [g, want] : cases) {
    Tin tin;
    for (Vec3 v : {Vec3{0, 0, 0}, Vec3{1, 0, 0}, Vec3{0, 1, 0}}) tin.vertices.push_back({v.x, v.y, g.x * v.x + g.y * v.y});
    tin.triangles = {{0, 1, 2}};
    tin.neighbours = {{kNone, kNone, kNone}};
    const std::string path = tmp / ("a" + std::to_string(i++) + ".gpkg");
    write_tin_polygons(tin, path, {});
    DatasetPtr ds = open_vector(path);
    ASSERT_TRUE(ds);
    std::unique_ptr<OGRFeature> f(ds->GetLayer(0)->GetNextFeature());
    ASSERT_TRUE(f);
    EXPECT_NEAR(f->GetFieldAsDouble("ASPECT_DEG"), want, 1e-9);
    EXPECT_NEAR(f->GetFieldAsDouble("SLOPE_DEG"), 45, 1e-9);
  }
}

}  // namespace
}  // namespace tinopt
