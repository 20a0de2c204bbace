// A raster's TIN follows the outline of its valid pixels in the raster's own grid (issue 12): a lon/lat DEM
// gives exactly the triangles of its grid, no contour runs along its border, and nodata holes stay open.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <set>
#include <string>
#include <vector>

#include <gdal_priv.h>
#include <ogr_spatialref.h>

#include "contour/contour.h"
#include "core/validate.h"
#include "io/tin_io.h"
#include "pipeline/run_pipeline.h"
#include "pipeline/stages.h"
#include "pipeline/tiles.h"
#include "terrains.h"
#include "test_util.h"
#include "tiled_run.h"

namespace tinopt {
namespace {

constexpr double kNodata = -9999;
constexpr double kArcSec3 = 1.0 / 1200;  // 3″, an SRTM / Copernicus GLO-90 pixel

// A Float32 lon/lat GeoTIFF (EPSG:4326), nx × ny pixels of 3″ from (11°E, 47.5°N) down and right, heights
// from the road terrain's hillside at 1.25 m per pixel; `hole(col, row)` pixels are nodata.
void write_lonlat_dem(const std::string& path, int nx, int ny, const std::function<bool(int, int)>& hole = {}) {
  GDALAllRegister();
  GDALDriver* drv = GetGDALDriverManager()->GetDriverByName("GTiff");
  ASSERT_NE(drv, nullptr);
  GDALDataset* ds = drv->Create(path.c_str(), nx, ny, 1, GDT_Float32, nullptr);
  ASSERT_NE(ds, nullptr);
  double gt[6] = {11.0, kArcSec3, 0, 47.5, 0, -kArcSec3};
  ds->SetGeoTransform(gt);
  OGRSpatialReference srs;
  srs.importFromEPSG(4326);
  ds->SetSpatialRef(&srs);
  GDALRasterBand* band = ds->GetRasterBand(1);
  band->SetNoDataValue(kNodata);
  const terrains::RoadParams road{.origin_x = 0, .origin_y = 0};
  std::vector<float> row(static_cast<std::size_t>(nx));
  for (int r = 0; r < ny; ++r) {
    for (int c = 0; c < nx; ++c)
      row[c] = hole && hole(c, r) ? static_cast<float>(kNodata) : static_cast<float>(terrains::hill_height(road, 1.25 * c, 1.25 * r));
    ASSERT_EQ(band->RasterIO(GF_Write, 0, r, nx, 1, row.data(), nx, 1, GDT_Float32, 0, 0), CE_None);
  }
  GDALClose(ds);
}

struct Segment {
  Vec3 a, b;
};

std::vector<Segment> boundary_edges(const Tin& tin) {
  std::vector<Segment> out;
  for (std::size_t t = 0; t < tin.triangles.size(); ++t)
    for (Index i = 0; i < 3; ++i)
      if (tin.neighbours[t][i] == kNone)
        out.push_back({tin.vertices[tin.triangles[t][next3(i)]], tin.vertices[tin.triangles[t][prev3(i)]]});
  return out;
}

double distance_to(const Vec3& p, const Segment& s) {
  const double dx = s.b.x - s.a.x, dy = s.b.y - s.a.y;
  const double f = std::clamp(((p.x - s.a.x) * dx + (p.y - s.a.y) * dy) / (dx * dx + dy * dy), 0.0, 1.0);
  return std::hypot(p.x - s.a.x - f * dx, p.y - s.a.y - f * dy);
}

double distance_to(const Vec3& p, const std::vector<Segment>& outline) {
  double d = HUGE_VAL;
  for (const Segment& s : outline) d = std::min(d, distance_to(p, s));
  return d;
}

// The length of the TIN's contours (every 0.5 m) whose segments lie within `tol` of `outline` (both ends and
// the middle: a curve crossing a corner triangle has its ends on the outline, not its middle).
double contour_length_along(const Tin& tin, const std::vector<Segment>& outline, double tol, double* total) {
  double zmin = HUGE_VAL, zmax = -HUGE_VAL;
  for (const Vec3& v : tin.vertices) zmin = std::min(zmin, v.z), zmax = std::max(zmax, v.z);
  const std::vector<ContourLine> lines = contour(tin, contour_levels(zmin, zmax, {.interval = 0.5, .offset = 0, .fixed = {}}));
  double along = 0;
  *total = 0;
  for (const ContourLine& l : lines)
    for (std::size_t i = 0; i + 1 < l.points.size(); ++i) {
      const double len = std::hypot(l.points[i + 1].x - l.points[i].x, l.points[i + 1].y - l.points[i].y);
      *total += len;
      const Vec3 &a = l.points[i], &b = l.points[i + 1], mid{0.5 * (a.x + b.x), 0.5 * (a.y + b.y), 0};
      if (distance_to(a, outline) < tol && distance_to(mid, outline) < tol && distance_to(b, outline) < tol) along += len;
    }
  return along;
}

// outline false: the convex hull as it was before the outline and the hull-sliver rule.
PointsTin dem_tin(const std::string& path, bool outline) {
  PointReadOptions read;
  read.raster.outline = outline;
  TriangulateOptions triangulate;
  if (!outline) triangulate.sliver_ratio = 0;
  return points_to_tin({path}, read, triangulate, {});
}

TEST(RasterOutline, LonLatDemGivesExactlyTheGridsTrianglesAndNoContourAlongItsBorder) {
  test::TempDir tmp;
  const std::string path = tmp / "lonlat.tif";
  const int nx = 160, ny = 120;
  write_lonlat_dem(path, nx, ny);
  const PointsTin clipped = dem_tin(path, true);
  ASSERT_TRUE(clipped.frame.geographic);
  const Tin& tin = clipped.triangulation.tin;
  EXPECT_EQ(tin.triangles.size(), 2u * (nx - 1) * (ny - 1));
  EXPECT_EQ(tin.vertices.size(), static_cast<std::size_t>(nx) * ny);
  EXPECT_TRUE(validate(tin).ok);
  ASSERT_EQ(clipped.boundary.size(), 1u);  // the outline, reported like a boundary file
  EXPECT_EQ(clipped.boundary[0].points, 2u * (nx + ny) - 4);

  // The convex hull in the metric frame: the fan of slivers along the curved border, with contours in it.
  const PointsTin hull = dem_tin(path, false);
  EXPECT_GT(hull.triangulation.tin.triangles.size(), tin.triangles.size());
  const std::vector<Segment> outline = boundary_edges(tin);  // in the frame, like both TINs
  const double tol = 0.5;  // metres; a pixel is about 63 × 93 m here
  double total = 0;
  const double along_hull = contour_length_along(hull.triangulation.tin, outline, tol, &total);
  EXPECT_GT(along_hull, 0.01 * total);
  EXPECT_EQ(contour_length_along(tin, outline, tol, &total), 0.0);
  EXPECT_GT(total, 0.0);
}

TEST(RasterOutline, FromTheCommandLineSameBytesEveryTimeAndTheOldHullOnRequest) {
  test::TempDir tmp;
  const std::string dem = tmp / "lonlat.tif";
  write_lonlat_dem(dem, 60, 50);
  auto faces = [&](const std::string& ply) {
    const test::RunResult s = test::run_tinopt("stats --json '" + ply + "'", tmp);
    const std::size_t at = s.out.find("\"faces\":");
    return at == std::string::npos ? -1L : std::stol(s.out.substr(at + 8));
  };
  for (const char* name : {"a.ply", "b.ply"}) {
    const test::RunResult r = test::run_tinopt("triangulate '" + dem + "' -q -o '" + (tmp / name) + "'", tmp);
    ASSERT_EQ(r.status, 0) << r.err;
  }
  EXPECT_EQ(faces(tmp / "a.ply"), 2L * 59 * 49);
  EXPECT_EQ(test::read_file(tmp / "a.ply"), test::read_file(tmp / "b.ply"));
  const test::RunResult hull =
      test::run_tinopt("triangulate '" + dem + "' --raster-hull --sliver-ratio 0 -q -o '" + (tmp / "hull.ply") + "'", tmp);
  ASSERT_EQ(hull.status, 0) << hull.err;
  EXPECT_GT(faces(tmp / "hull.ply"), 2L * 59 * 49);
  const test::RunResult bad = test::run_tinopt("triangulate '" + dem + "' --sliver-ratio -1 -o '" + (tmp / "x.ply") + "'", tmp);
  EXPECT_NE(bad.status, 0);
  EXPECT_FALSE(std::filesystem::exists(tmp / "x.ply"));
}

TEST(RasterOutline, NodataHolesStayOpenAndTheirPixelsGetNoTriangle) {
  test::TempDir tmp;
  const std::string path = tmp / "lake.tif";
  const int nx = 40, ny = 30;
  // A lake of 8 × 6 nodata pixels, and a nodata corner.
  auto hole = [](int c, int r) { return (c >= 10 && c < 18 && r >= 8 && r < 14) || (c + r < 3); };
  write_lonlat_dem(path, nx, ny, hole);
  const PointsTin p = dem_tin(path, true);
  const Tin& tin = p.triangulation.tin;
  const Validation v = validate(tin);
  EXPECT_TRUE(v.ok) << (v.problems.empty() ? "" : v.problems[0]);
  EXPECT_EQ(v.boundary_loops, 2u);
  // Cells of 4 valid pixels give 2 triangles, of 3 one: around the lake's 4 corners and the cut corner's 3.
  std::size_t expect = 0;
  for (int r = 0; r + 1 < ny; ++r)
    for (int c = 0; c + 1 < nx; ++c) {
      const int n = !hole(c, r) + !hole(c + 1, r) + !hole(c, r + 1) + !hole(c + 1, r + 1);
      expect += n == 4 ? 2 : n == 3 ? 1 : 0;
    }
  EXPECT_EQ(tin.triangles.size(), expect);
  // The convex hull bridges the lake and the cut corner.
  const Tin hull = dem_tin(path, false).triangulation.tin;
  EXPECT_GT(hull.triangles.size(), tin.triangles.size());
}

// Tiled runs follow the outline too: a lon/lat DEM with a lake, in 3 x 3 tiles, merges into exactly the
// single run's TIN, lake open, no triangle over the nodata corner.
TEST(RasterOutline, TiledRunOfALonLatDemWithALakeIsTheSingleRunsTin) {
  test::TempDir tmp;
  const std::string path = tmp / "lake.tif";
  auto hole = [](int c, int r) { return (c >= 30 && c < 44 && r >= 20 && r < 31) || (c + r < 6); };
  write_lonlat_dem(path, 90, 70, hole);  // about 5.6 x 6.5 km
  RunOptions o;
  o.inputs = {path};
  o.optimize.strategy = Strategy::None;
  o.html = false;
  o.contour_format = "geojson";
  const test::Tiled t = test::tiled_run(o, tmp / "job", tmp / "merged", 2500);
  ASSERT_GE(t.job.tiles.size(), 9u);
  EXPECT_TRUE(t.job.constraints);
  const RunResult& merged = t.merged;
  o.outdir = tmp / "single";
  const RunResult single = run_pipeline(o);
  const Tin a = read_tin(tmp / "merged/delaunay.ply"), b = read_tin(tmp / "single/delaunay.ply");
  ASSERT_EQ(a.triangles.size(), b.triangles.size());
  EXPECT_TRUE(test::triangle_set(a) == test::triangle_set(b));
  const Validation v = validate(a);
  EXPECT_TRUE(v.ok) << (v.problems.empty() ? "" : v.problems[0]);
  EXPECT_EQ(v.boundary_loops, 2u);
  EXPECT_EQ(merged.report["constraints"]["boundary_files"], single.report["constraints"]["boundary_files"]);
  EXPECT_EQ(merged.report["contours"]["delaunay"]["features"], single.report["contours"]["delaunay"]["features"]);
}

}  // namespace
}  // namespace tinopt
