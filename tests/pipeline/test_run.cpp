// `tinopt run` end to end, and the lon/lat round trip through the metric frame.
#include <gtest/gtest.h>
#include <ogrsf_frmts.h>

#include <GeographicLib/UTMUPS.hpp>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "crs/gdal_util.h"
#include "terrains.h"
#include "test_util.h"
#include "io/text_reader.h"
#include "io/tin_io.h"

namespace tinopt {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const std::string kRoad = std::string(TINOPT_SOURCE_DIR) + "/testdata/road.xyz";

struct Layer {
  std::string geometry;
  std::size_t features = 0;
  std::vector<double> elev;
  std::vector<std::vector<std::array<double, 2>>> lines;
  bool has_crs = false;
};

Layer read_layer(const std::string& path) {
  gdal_register_once();
  GDALDatasetUniquePtr ds(GDALDataset::Open(path.c_str(), GDAL_OF_VECTOR | GDAL_OF_READONLY));
  if (!ds) throw std::runtime_error("OGR cannot open " + path);
  OGRLayer* layer = ds->GetLayer(0);
  Layer out;
  out.geometry = OGRGeometryTypeToName(layer->GetGeomType());
  out.has_crs = layer->GetSpatialRef() != nullptr;
  for (const auto& f : *layer) {
    ++out.features;
    const int field = f->GetFieldIndex("ELEV");
    if (field >= 0) out.elev.push_back(f->GetFieldAsDouble(field));
    std::vector<std::array<double, 2>> pts;
    if (const OGRGeometry* g = f->GetGeometryRef(); g && wkbFlatten(g->getGeometryType()) == wkbLineString) {
      for (const OGRPoint& p : *g->toLineString()) pts.push_back({p.getX(), p.getY()});
    }
    out.lines.push_back(std::move(pts));
  }
  return out;
}

json read_json(const std::string& path) { return json::parse(test::read_file(path)); }

class RunOnRoad : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    tmp_ = new test::TempDir;
    result_ = new test::RunResult(test::run_tinopt("run '" + kRoad + "' -o '" + (*tmp_ / "out") + "' --seed 7", *tmp_));
  }
  static void TearDownTestSuite() {
    delete result_;
    delete tmp_;
  }
  static std::string out(const std::string& name) { return *tmp_ / ("out/" + name); }
  static test::TempDir* tmp_;
  static test::RunResult* result_;
};
test::TempDir* RunOnRoad::tmp_ = nullptr;
test::RunResult* RunOnRoad::result_ = nullptr;

TEST_F(RunOnRoad, WritesEveryFileAndPrintsTheReportPath) {
  ASSERT_EQ(result_->status, 0) << result_->err;
  for (const char* name : {"delaunay.ply", "optimized.ply", "contours-delaunay.shp", "contours-delaunay.dbf",
                           "contours-delaunay.shx", "contours-optimized.shp", "report.json", "report.html"})
    EXPECT_TRUE(fs::exists(out(name))) << name;
  EXPECT_EQ(result_->out, out("report.html") + "\n");
  // Nothing else: no staging folder, no temporary.
  std::size_t entries = 0;
  for (const auto& e : fs::directory_iterator(*tmp_ / "out")) {
    ++entries;
    EXPECT_NE(e.path().filename().string()[0], '.') << e.path();
  }
  EXPECT_EQ(entries, 10u);
}

TEST_F(RunOnRoad, ReportAgreesWithStatsOfTheWrittenTins) {
  ASSERT_EQ(result_->status, 0) << result_->err;
  const json r = read_json(out("report.json"));
  const std::size_t points = read_text_points(kRoad, {}).points.size();
  EXPECT_EQ(r["input"]["points_read"].get<std::size_t>(), points);
  EXPECT_EQ(r["input"]["files"][0]["format"], "text");
  for (const char* which : {"delaunay", "optimized"}) {
    const std::string file = std::string(which) + ".ply";
    const test::RunResult s = test::run_tinopt("stats --json '" + out(file) + "'", *tmp_);
    ASSERT_EQ(s.status, 0) << s.err;
    const json st = json::parse(s.out);
    const json& t = r["tins"][which];
    EXPECT_EQ(t["file"], file);
    EXPECT_EQ(t["vertices"], st["vertices"]);
    EXPECT_EQ(t["faces"], st["faces"]);
    EXPECT_DOUBLE_EQ(t["xy_area"].get<double>(), st["xy_area"].get<double>());
    // run takes the energies from the optimiser and validates on two threads: the same figures, to the bit.
    EXPECT_EQ(t["energies"], st["energies"]);
    EXPECT_EQ(t["validation"], st["validation"]);
    EXPECT_TRUE(st["validation"]["ok"].get<bool>());
  }
  // Table 1: the optimiser's own figures match the TINs' energies at the chosen gamma.
  const json& o = r["optimize"];
  EXPECT_EQ(o["strategy"], "anneal");
  EXPECT_EQ(o["gamma"], 4);
  EXPECT_EQ(o["seed"], 7);
  EXPECT_LT(o["F_after"].get<double>(), o["F_before"].get<double>());
  EXPECT_NEAR(o["energies"]["after"]["Fc"].get<double>(), r["tins"]["optimized"]["energies"]["Fc"].get<double>(),
              1e-9 * o["F_after"].get<double>());
  EXPECT_LT(r["tins"]["optimized"]["energies"]["Fc"].get<double>(), r["tins"]["delaunay"]["energies"]["Fc"].get<double>());
  // The surfaces differ, but by less than the height range, and only where edges were swapped.
  EXPECT_GT(r["difference"]["max_abs"].get<double>(), 0);
  EXPECT_LT(r["difference"]["max_abs"].get<double>(),
            r["tins"]["delaunay"]["zmax"].get<double>() - r["tins"]["delaunay"]["zmin"].get<double>());
  for (const char* stage : {"read", "triangulate", "optimize", "contour", "write_tins", "render", "total"})
    EXPECT_TRUE(r["timings"][stage].is_number()) << stage;
  EXPECT_GT(r["peak_memory_bytes"].get<double>(), 1e6);
  // The peak after each stage never falls, and the last one is the run's (report.json is written after).
  double before = 0;
  for (const char* stage : {"read", "triangulate", "optimize", "write_tins", "stats", "contour", "write_contours",
                            "difference", "render"}) {
    const double after = r["peak_memory_after"][stage].get<double>();
    EXPECT_GE(after, before) << stage;
    before = after;
  }
  EXPECT_LE(before, r["peak_memory_bytes"].get<double>());
}

TEST_F(RunOnRoad, ContoursMatchTinoptContourRunSeparately) {
  ASSERT_EQ(result_->status, 0) << result_->err;
  const json r = read_json(out("report.json"));
  const json& c = r["contours"];
  const double interval = c["interval"].get<double>();
  const std::size_t levels = c["levels"].get<std::size_t>();
  EXPECT_GE(levels, 20u);  // the automatic interval
  EXPECT_LE(levels, 40u);
  for (const char* which : {"delaunay", "optimized"}) {
    const Layer mine = read_layer(out(std::string("contours-") + which + ".shp"));
    EXPECT_EQ(mine.geometry, "Line String");
    EXPECT_EQ(mine.features, c[which]["features"].get<std::size_t>());
    const std::string separate = *tmp_ / (std::string("separate-") + which + ".gpkg");
    char i[32];
    std::snprintf(i, sizeof i, "%.17g", interval);
    const test::RunResult s =
        test::run_tinopt("contour '" + out(std::string(which) + ".ply") + "' -o '" + separate + "' -i " + i, *tmp_);
    ASSERT_EQ(s.status, 0) << s.err;
    const Layer other = read_layer(separate);
    EXPECT_EQ(other.features, mine.features);
    EXPECT_EQ(other.elev, mine.elev);
    ASSERT_EQ(other.lines.size(), mine.lines.size());
    for (std::size_t k = 0; k < mine.lines.size(); ++k) EXPECT_EQ(other.lines[k], mine.lines[k]) << "line " << k;
  }
}

TEST_F(RunOnRoad, PageEmbedsThePicturesAndTheTables) {
  ASSERT_EQ(result_->status, 0) << result_->err;
  const std::string html = test::read_file(out("report.html"));
  std::size_t images = 0;
  for (std::size_t at = html.find("data:image/png;base64,"); at != std::string::npos;
       at = html.find("data:image/png;base64,", at + 1))
    ++images;
  EXPECT_EQ(images, 8u);  // two wireframes, two insets, two contour maps, the difference, the histogram
  EXPECT_NE(html.find("Table 1"), std::string::npos);
  EXPECT_NE(html.find("Table 2"), std::string::npos);
  EXPECT_EQ(html.find("src=\"http"), std::string::npos);  // self-contained
}

// What may differ between two runs with the same seed: report.json's "timings", "peak_memory_bytes",
// "peak_memory_after" and
// optimize "seconds" and "stage_seconds", the same figures in report.html, and the command line (here: the output folder).
std::string without_run_specifics(const std::string& dir, const std::string& name) {
  std::string text = test::read_file(dir + "/" + name);
  for (std::size_t at; (at = text.find(dir)) != std::string::npos;) text.replace(at, dir.size(), "OUT");
  if (name == "report.json") {
    json j = json::parse(text);
    j.erase("timings");
    j.erase("peak_memory_bytes");
    j.erase("peak_memory_after");
    j["optimize"].erase("seconds");
    j["optimize"].erase("stage_seconds");
    return j.dump();
  }
  if (name == "report.html") {
    char cell[64];  // the optimiser table's seconds cell
    std::snprintf(cell, sizeof cell, ">%.2f<", read_json(dir + "/report.json")["optimize"]["seconds"].get<double>());
    if (const std::size_t at = text.find(cell); at != std::string::npos) text.replace(at, std::strlen(cell), "><");
    const std::size_t t = text.find("<h2>Timings</h2>"), end = text.find("MiB.</p>", t);
    if (t != std::string::npos && end != std::string::npos) text.erase(t, end - t);
  }
  return text;
}

// Every file of every format, byte for byte, without SOURCE_DATE_EPOCH: outputs are reproducible by default.
TEST(Run, SameSeedSameBytes) {
  unsetenv("SOURCE_DATE_EPOCH");
  const std::vector<std::string> variants{"--tin-format ply --contour-format shp",
                                          "--tin-format xml --contour-format gpkg --no-html",
                                          "--tin-format obj --contour-format geojson --no-html --strategy greedy",
                                          "--tin-format off --contour-format fgb --no-html --strategy greedy",
                                          "--tin-format shp --contour-format dxf --no-html --strategy greedy",
                                          "--tin-format gpkg --contour-format csv --no-html --strategy greedy"};
  for (const std::string& v : variants) {
    test::TempDir tmp;
    for (const char* dir : {"a", "b"}) {
      const test::RunResult r = test::run_tinopt("run '" + kRoad + "' -o '" + (tmp / dir) + "' --seed 3 " + v + " -q", tmp);
      ASSERT_EQ(r.status, 0) << v << ": " << r.err;
    }
    std::size_t files = 0;
    for (const auto& e : fs::directory_iterator(tmp.path / "a")) {
      const std::string name = e.path().filename().string();
      ASSERT_TRUE(fs::exists(tmp.path / "b" / name)) << v << ": " << name;
      EXPECT_TRUE(without_run_specifics(tmp / "a", name) == without_run_specifics(tmp / "b", name)) << v << ": " << name << " differs";
      ++files;
    }
    EXPECT_GE(files, 5u) << v;
  }
}

// The formats only the tables' rows gave `run` (shapefile TINs, CSV contours) are written too.
TEST(Run, WritesEveryTableFormat) {
  test::TempDir tmp;
  const test::RunResult r = test::run_tinopt("run '" + kRoad + "' -o '" + (tmp / "out") +
                                                 "' --no-html --strategy none --tin-format shp --contour-format csv -q",
                                             tmp);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_GT(read_layer(tmp / "out/optimized.shp").features, 0u);
  EXPECT_GT(read_layer(tmp / "out/contours-delaunay.csv").features, 0u);
}

TEST(Run, NonEmptyOutdirNeedsOverwrite) {
  test::TempDir tmp;
  fs::create_directory(tmp / "out");
  test::write_file(tmp / "out/delaunay.ply", "not mine");
  const test::RunResult r = test::run_tinopt("run '" + kRoad + "' -o '" + (tmp / "out") + "' --no-html", tmp);
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("not empty; use --overwrite"), std::string::npos) << r.err;
  EXPECT_EQ(test::read_file(tmp / "out/delaunay.ply"), "not mine");
  const test::RunResult again =
      test::run_tinopt("run '" + kRoad + "' -o '" + (tmp / "out") + "' --no-html --overwrite -q", tmp);
  ASSERT_EQ(again.status, 0) << again.err;
  EXPECT_EQ(read_tin(tmp / "out/delaunay.ply").vertices.size(), read_text_points(kRoad, {}).points.size());
}

TEST(Run, AnErrorMidwayLeavesNoFinalFile) {
  test::TempDir tmp;
  // The bad record comes after thousands of good ones.
  std::string text = test::read_file(kRoad);
  text += "1.0 2.0 oops\n";
  test::write_file(tmp / "late.xyz", text);
  const test::RunResult r = test::run_tinopt("run '" + (tmp / "late.xyz") + "' -o '" + (tmp / "out") + "'", tmp);
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("late.xyz:"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  ASSERT_TRUE(fs::is_directory(tmp / "out"));
  EXPECT_TRUE(fs::is_empty(tmp / "out"));
}

TEST(Run, UnwritableOutdirFailsBeforeTheWork) {
  test::TempDir tmp;
  test::write_file(tmp / "file", "x");
  const test::RunResult r = test::run_tinopt("run '" + kRoad + "' -o '" + (tmp / "file/out") + "'", tmp);
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("cannot create the output folder"), std::string::npos) << r.err;
}

// Points in UTM zone 32N and the same points in lon/lat: triangulated and contoured in WGS 84, the curves
// land on the same ground as those of the UTM data, to well under a millimetre.
// The testdata road stretched from 200 m to about 5 km in UTM zone 32N, so the projection's curvature matters,
// as UTM and as lon/lat CSV text.
struct UtmAndLonLat {
  std::string utm = "x,y,z\n", lonlat = "lon,lat,z\n";
};
UtmAndLonLat stretched_road() {
  UtmAndLonLat out;
  std::string& utm = out.utm;
  std::string& lonlat = out.lonlat;
  char line[128];
  for (const Vec3& p : read_text_points(kRoad, {}).points) {
    // Points on the straight sides of the square would be collinear in UTM but not quite after the trip
    // through lon/lat, and the hull would differ by slivers: keep the corners and the inside only.
    const bool on_side = p.x == 500000 || p.x == 500200 || p.y == 5400000 || p.y == 5400200;
    const bool corner = (p.x == 500000 || p.x == 500200) && (p.y == 5400000 || p.y == 5400200);
    if (on_side && !corner) continue;
    // Stretched from 200 m to about 5 km so the projection's curvature matters.
    const double e = 500000 + 25 * (p.x - 500000), n = 5400000 + 25 * (p.y - 5400000);
    double lat = 0, lon = 0;
    GeographicLib::UTMUPS::Reverse(32, true, e, n, lat, lon);
    std::snprintf(line, sizeof line, "%.17g,%.17g,%.17g\n", e, n, p.z);
    utm += line;
    std::snprintf(line, sizeof line, "%.17g,%.17g,%.17g\n", lon, lat, p.z);
    lonlat += line;
  }
  return out;
}

TEST(LonLatRoundTrip, CurvesLandWhereTheUtmCurvesDo) {
  test::TempDir tmp;
  const UtmAndLonLat road = stretched_road();
  test::write_file(tmp / "utm.csv", road.utm);
  test::write_file(tmp / "lonlat.csv", road.lonlat);
  for (const auto& [name, crs] : {std::pair{"utm", "EPSG:32632"}, std::pair{"lonlat", "EPSG:4326"}}) {
    const std::string base = tmp / name;
    test::RunResult r = test::run_tinopt("triangulate '" + base + ".csv' --crs " + crs + " -o '" + base + ".ply'", tmp);
    ASSERT_EQ(r.status, 0) << r.err;
    r = test::run_tinopt("contour '" + base + ".ply' -i 1 -o '" + base + ".gpkg'", tmp);
    ASSERT_EQ(r.status, 0) << r.err;
    if (std::string(name) == "lonlat") {
      EXPECT_NE(r.err.find("UTM zone 32N"), std::string::npos) << r.err;
    }
  }
  const Layer a = read_layer(tmp / "utm.gpkg"), b = read_layer(tmp / "lonlat.gpkg");
  EXPECT_TRUE(a.has_crs);
  EXPECT_TRUE(b.has_crs);
  ASSERT_GT(a.features, 10u);
  ASSERT_EQ(a.features, b.features);
  EXPECT_EQ(a.elev, b.elev);
  // The two TINs number their triangles differently, so lines come in another order and rings start at
  // another point: match each lon/lat curve to the UTM curve of its level that lies closest.
  double worst = 0;
  for (std::size_t k = 0; k < b.lines.size(); ++k) {
    std::vector<std::array<double, 2>> projected;
    for (const auto& p : b.lines[k]) {
      int zone = 0;
      bool north = true;
      double e = 0, n = 0;
      GeographicLib::UTMUPS::Forward(p[1], p[0], zone, north, e, n, 32);
      projected.push_back({e, n});
    }
    double best = INFINITY;
    for (std::size_t j = 0; j < a.lines.size(); ++j) {
      if (a.elev[j] != b.elev[k] || a.lines[j].size() != projected.size()) continue;
      double far = 0;  // the largest distance from a lon/lat point to the nearest UTM point
      for (const auto& p : projected) {
        double near = INFINITY;
        for (const auto& q : a.lines[j]) near = std::min(near, std::hypot(p[0] - q[0], p[1] - q[1]));
        far = std::max(far, near);
      }
      best = std::min(best, far);
    }
    worst = std::max(worst, best);
  }
  EXPECT_LT(worst, 1e-3) << "metres";
}

// `run` on lon/lat points writes both TINs in lon/lat, one at a time, each lending its triangles to the one
// copy of the vertices in lon/lat: the report's figures are those of the written files, and the TINs keep
// their triangles for the contours, the difference and the pictures that come after.
TEST(LonLatRoundTrip, RunReportsTheLonLatTinsItWrote) {
  test::TempDir tmp;
  test::write_file(tmp / "lonlat.csv", stretched_road().lonlat);
  const test::RunResult r = test::run_tinopt("run '" + tmp / "lonlat.csv" + "' --crs EPSG:4326 -o '" + tmp / "out" + "' --strategy greedy", tmp);
  ASSERT_EQ(r.status, 0) << r.err;
  const json rep = read_json(tmp / "out/report.json");
  for (const char* which : {"delaunay", "optimized"}) {
    SCOPED_TRACE(which);
    const test::RunResult s = test::run_tinopt("stats --json '" + tmp / ("out/" + std::string(which) + ".ply") + "'", tmp);
    ASSERT_EQ(s.status, 0) << s.err;
    const json st = json::parse(s.out);
    const json& t = rep["tins"][which];
    EXPECT_EQ(t["faces"], st["faces"]);
    EXPECT_EQ(t["xy_area"], st["xy_area"]);
    EXPECT_EQ(t["energies"], st["energies"]);
    EXPECT_EQ(t["validation"], st["validation"]);
    EXPECT_EQ(t["metres"], st["metres"]);
    EXPECT_TRUE(st["validation"]["ok"].get<bool>());
    const Layer curves = read_layer(tmp / ("out/contours-" + std::string(which) + ".shp"));
    EXPECT_GT(curves.features, 10u);
    EXPECT_EQ(rep["contours"][which]["features"].get<std::size_t>(), curves.features);
  }
  // Square metres on the ellipsoid: the 5 km square (UTM shrinks distances by about 0.9996 there).
  EXPECT_NEAR(rep["tins"]["optimized"]["metres"]["xy_area"].get<double>(), 25e6, 0.005 * 25e6);
  EXPECT_GT(rep["difference"]["max_abs"].get<double>(), 0);
  EXPECT_LT(rep["difference"]["changed_fraction"].get<double>(), 0.5);
}

// --t_srs on optimize and contour: the outputs land in the target CRS (here UTM -> lon/lat).
TEST(LonLatRoundTrip, OptimizeAndContourTransformToTSrs) {
  test::TempDir tmp;
  test::RunResult r = test::run_tinopt("triangulate '" + kRoad + "' --crs EPSG:32632 -o '" + (tmp / "utm.ply") + "'", tmp);
  ASSERT_EQ(r.status, 0) << r.err;
  r = test::run_tinopt("optimize '" + (tmp / "utm.ply") + "' --strategy greedy --t_srs EPSG:4326 -o '" +
                           (tmp / "ll.ply") + "'",
                       tmp);
  ASSERT_EQ(r.status, 0) << r.err;
  const Tin utm = read_tin(tmp / "utm.ply"), ll = read_tin(tmp / "ll.ply");
  ASSERT_EQ(ll.vertices.size(), utm.vertices.size());
  for (std::size_t i = 0; i < ll.vertices.size(); i += 97) {
    double lat = 0, lon = 0;
    GeographicLib::UTMUPS::Reverse(32, true, utm.vertices[i].x, utm.vertices[i].y, lat, lon);
    EXPECT_NEAR(ll.vertices[i].x, lon, 1e-9);
    EXPECT_NEAR(ll.vertices[i].y, lat, 1e-9);
    EXPECT_EQ(ll.vertices[i].z, utm.vertices[i].z);
  }
  r = test::run_tinopt("contour '" + (tmp / "utm.ply") + "' -i 2 --t_srs EPSG:4326 -o '" + (tmp / "c.gpkg") + "'", tmp);
  ASSERT_EQ(r.status, 0) << r.err;
  const Layer c = read_layer(tmp / "c.gpkg");
  ASSERT_GT(c.features, 0u);
  // The same contours as in UTM, each vertex transformed: compared with GeographicLib's inverse UTM.
  r = test::run_tinopt("contour '" + (tmp / "utm.ply") + "' -i 2 -o '" + (tmp / "c_utm.gpkg") + "'", tmp);
  ASSERT_EQ(r.status, 0) << r.err;
  const Layer cu = read_layer(tmp / "c_utm.gpkg");
  ASSERT_EQ(c.lines.size(), cu.lines.size());
  EXPECT_EQ(c.elev, cu.elev);
  std::size_t compared = 0;
  for (std::size_t j = 0; j < c.lines.size(); ++j) {
    ASSERT_EQ(c.lines[j].size(), cu.lines[j].size()) << "line " << j;
    for (std::size_t k = 0; k < c.lines[j].size(); ++k, ++compared) {
      double lat = 0, lon = 0;
      GeographicLib::UTMUPS::Reverse(32, true, cu.lines[j][k][0], cu.lines[j][k][1], lat, lon);
      EXPECT_NEAR(c.lines[j][k][0], lon, 1e-9) << "line " << j << " vertex " << k;  // 1e-9 degrees: 0.1 mm
      EXPECT_NEAR(c.lines[j][k][1], lat, 1e-9) << "line " << j << " vertex " << k;
    }
  }
  EXPECT_GT(compared, 100u);
  r = test::run_tinopt("triangulate '" + kRoad + "' -o '" + (tmp / "nocrs.ply") + "'", tmp);
  ASSERT_EQ(r.status, 0) << r.err;
  r = test::run_tinopt("contour '" + (tmp / "nocrs.ply") + "' -i 2 --t_srs EPSG:4326 -o '" + (tmp / "x.gpkg") + "'", tmp);
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("--t_srs needs the TIN's CRS"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(tmp / "x.gpkg"));
}

// The road without crease points, its four creases as 3D breaklines (GeoJSON), clipped to a polygon with
// a hole, through the command line: the report says what the constraints did and the optimiser kept them.
TEST(RunWithConstraints, BreaklinesBoundaryAndMaxEdgeFromTheCommandLine) {
  test::TempDir tmp;
  const terrains::RoadParams p;
  std::vector<Vec3> points = terrains::sample_road(p, terrains::kRoadSampling);
  std::erase_if(points, [&](const Vec3& q) { return terrains::distance_to_crease(p, q.x, q.y) < 0.05; });
  std::string xyz;
  char line[128];
  for (const Vec3& q : points) {
    std::snprintf(line, sizeof line, "%.17g %.17g %.17g\n", q.x, q.y, q.z);
    xyz += line;
  }
  test::write_file(tmp / "road.xyz", xyz);
  std::string features;
  for (const terrains::RoadCreaseLine& l : terrains::road_crease_lines(p, 3.0)) {
    std::string coords;
    for (const Vec3& q : l.points) {
      std::snprintf(line, sizeof line, "%s[%.17g, %.17g, %.17g]", coords.empty() ? "" : ", ", q.x, q.y, q.z);
      coords += line;
    }
    features += std::string(features.empty() ? "" : ",") +
                R"({"type": "Feature", "properties": {}, "geometry": {"type": "LineString", "coordinates": [)" + coords + "]}}";
  }
  test::write_file(tmp / "creases.geojson", R"({"type": "FeatureCollection", "features": [)" + features + "]}");
  const double x0 = p.origin_x, y0 = p.origin_y;
  auto pt = [&](double u, double v) {
    std::snprintf(line, sizeof line, "[%.17g, %.17g]", x0 + u, y0 + v);
    return std::string(line);
  };
  test::write_file(tmp / "area.geojson",
                   R"({"type": "FeatureCollection", "features": [{"type": "Feature", "properties": {}, "geometry":
                   {"type": "Polygon", "coordinates": [[)" + pt(10, 10) + "," + pt(190, 10) + "," + pt(190, 190) + "," +
                       pt(10, 190) + "],[" + pt(140, 30) + "," + pt(140, 60) + "," + pt(170, 60) + "," + pt(170, 30) +
                       "]]}}]}");
  const test::RunResult r = test::run_tinopt(
      "run '" + (tmp / "road.xyz") + "' --breaklines '" + (tmp / "creases.geojson") + "' --boundary '" +
          (tmp / "area.geojson") + "' --max-edge 12 -o '" + (tmp / "out") + "' --no-html --chains 1",
      tmp);
  ASSERT_EQ(r.status, 0) << r.err;
  const json j = read_json(tmp / "out/report.json");
  const json& c = j["constraints"];
  EXPECT_EQ(c["breaklines"].get<int>(), 4);
  EXPECT_GT(c["constrained_edges"].get<int>(), 4 * 60);  // 200 m of crease each, every 3 m, plus the rings
  EXPECT_GT(c["points_outside_boundary"].get<int>(), 500);
  EXPECT_EQ(c["lines_2d_draped"].get<int>(), 2);  // the boundary's two rings are 2D
  EXPECT_GT(j["optimize"]["rejected"]["locked"].get<int>(), 0);
  for (const char* tin : {"delaunay", "optimized"}) {
    const json& v = j["tins"][tin]["validation"];
    EXPECT_TRUE(v["ok"].get<bool>()) << tin << " " << v.dump();
    EXPECT_EQ(v["boundary_loops"].get<int>(), 2) << tin;  // the outer ring and the hole
  }
  EXPECT_NE(r.err.find("creases.geojson: 4 lines"), std::string::npos) << r.err;
  EXPECT_EQ(c["max_edge"].get<double>(), 12);
  EXPECT_GT(c["vertices_splitting_long_segments"].get<int>(), 4 * 14);  // the rings' 180 m and 30 m sides

  // --max-edge alone: triangles removed and counted, every TIN still valid.
  const test::RunResult m = test::run_tinopt(
      "run '" + (tmp / "road.xyz") + "' --max-edge 6 -o '" + (tmp / "trim") + "' --no-html --chains 1", tmp);
  ASSERT_EQ(m.status, 0) << m.err;
  const json k = read_json(tmp / "trim/report.json");
  EXPECT_EQ(k["constraints"]["max_edge"].get<double>(), 6);
  EXPECT_GT(k["constraints"]["max_edge_removed"].get<int>(), 0);
  EXPECT_EQ(k["tins"]["delaunay"]["validation"]["unused_vertices"].get<int>(), 0);  // no point left out
  for (const char* tin : {"delaunay", "optimized"}) EXPECT_TRUE(k["tins"][tin]["validation"]["ok"].get<bool>()) << tin;
}

}  // namespace
}  // namespace tinopt
