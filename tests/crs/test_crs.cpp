// Tests of the CRS utilities, the metric frame for lon/lat data, geodesic measures, and lon/lat through the CLI.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <ogr_spatialref.h>

#include <GeographicLib/UTMUPS.hpp>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "crs/crs.h"
#include "triangulate/delaunay.h"
#include "core/error.h"
#include "core/exact_sum.h"
#include "core/fork_join.h"
#include "core/rng.h"
#include "crs/frame.h"
#include "crs/geodesic.h"
#include "crs/metric_frame.h"
#include "mesh_fixtures.h"
#include "test_util.h"
#include "io/tin_io.h"

namespace {

using ::testing::HasSubstr;
using tinopt::MetricFrame;
using tinopt::Vec3;
using tinopt::test::TempDir;

constexpr double kUsFoot = 1200.0 / 3937.0;
constexpr double kDegToM = 111320;  // metres per degree of latitude, near enough for tolerances

using tinopt::test::error_of;

// ---- crs.h

TEST(Crs, GeographicAndProjected) {
  const std::string wgs84 = tinopt::crs_from_user_input("EPSG:4326");
  const std::string utm = tinopt::crs_from_user_input("EPSG:25832");
  EXPECT_TRUE(tinopt::crs_is_geographic(wgs84));
  EXPECT_FALSE(tinopt::crs_is_geographic(utm));
  EXPECT_EQ(tinopt::crs_name(utm), "ETRS89 / UTM zone 32N");
  EXPECT_EQ(tinopt::crs_linear_unit_metres(utm), 1.0);
  EXPECT_EQ(tinopt::crs_vertical_unit_metres(utm), 1.0);  // no vertical CRS
  EXPECT_EQ(tinopt::crs_normalize(utm), utm);
  EXPECT_EQ(tinopt::crs_ellipsoid(utm).a, 6378137.0);
  EXPECT_NEAR(1 / tinopt::crs_ellipsoid(utm).f, 298.257222101, 1e-9);  // GRS 80
  EXPECT_EQ(tinopt::crs_name(""), "unknown CRS");
}

TEST(Crs, UsSurveyFeet) {
  // NAD83 / UTM zone 15N + NAVD88 height (ftUS): metres across, US survey feet up.
  const std::string compound = tinopt::crs_from_user_input("EPSG:26915+6360");
  EXPECT_FALSE(tinopt::crs_is_geographic(compound));
  EXPECT_EQ(tinopt::crs_linear_unit_metres(compound), 1.0);
  EXPECT_NEAR(tinopt::crs_vertical_unit_metres(compound), 0.3048006096, 1e-10);
  EXPECT_NEAR(tinopt::crs_vertical_unit_metres(compound), kUsFoot, 1e-15);
  // NAD83 / New York Long Island (ftUS).
  EXPECT_NEAR(tinopt::crs_linear_unit_metres(tinopt::crs_from_user_input("EPSG:2263")), kUsFoot, 1e-15);
}

// Without a vertical CRS, z is taken in the horizontal unit of a projected CRS (lidar in feet has z in
// feet) and in metres for lon/lat; the frame then leaves z alone.
TEST(Crs, ZUnitWithoutAVerticalCrs) {
  const std::string feet = tinopt::crs_from_user_input("EPSG:2263");
  EXPECT_NEAR(tinopt::crs_z_unit_metres(feet), kUsFoot, 1e-15);
  EXPECT_EQ(tinopt::crs_vertical_unit_metres(feet), 1.0);
  EXPECT_EQ(tinopt::crs_z_unit_metres(tinopt::crs_from_user_input("EPSG:4326")), 1.0);
  EXPECT_NEAR(tinopt::crs_z_unit_metres(tinopt::crs_from_user_input("EPSG:26915+6360")), kUsFoot, 1e-15);
  EXPECT_EQ(tinopt::crs_z_unit_metres(""), 1.0);
  std::vector<tinopt::Vec3> pts{{1000, 2000, 30}};
  const tinopt::GeometryFrame f = tinopt::prepare_for_geometry(pts, feet);
  EXPECT_EQ(f.z_scale, 1.0);
  EXPECT_TRUE(f.units_note.empty()) << f.units_note;
  EXPECT_EQ(pts[0].z, 30.0);
}

TEST(Crs, BadTextNamed) {
  EXPECT_THAT(error_of([] { tinopt::crs_from_user_input("EPSG:99999999"); }), HasSubstr("'EPSG:99999999'"));
  EXPECT_THAT(error_of([] { tinopt::crs_from_user_input("no such crs"); }),
              HasSubstr("'no such crs' is not a CRS GDAL understands"));
}

TEST(Crs, TransformKnownPointAndRoundTrip) {
  const std::string wgs84 = tinopt::crs_from_user_input("EPSG:4326");
  const std::string utm = tinopt::crs_from_user_input("EPSG:32632");
  // The origin of a UTM zone's false easting on the equator is its central meridian (9°E for zone 32).
  std::vector<Vec3> p = {{500000, 0, 5}};
  tinopt::transform_points(p, utm, wgs84);
  EXPECT_NEAR(p[0].x, 9, 1e-12);  // x = longitude: traditional GIS order
  EXPECT_NEAR(p[0].y, 0, 1e-12);
  EXPECT_EQ(p[0].z, 5);
  std::vector<Vec3> grid;
  for (int i = 0; i < 20; ++i)
    for (int j = 0; j < 20; ++j) grid.push_back({400000 + 10000.0 * i, 5200000 + 15000.0 * j, 100.0 + i});
  std::vector<Vec3> back = grid;
  tinopt::transform_points(back, utm, wgs84);
  tinopt::transform_points(back, wgs84, utm);
  for (std::size_t k = 0; k < grid.size(); ++k) {
    EXPECT_NEAR(back[k].x, grid[k].x, 1e-6);
    EXPECT_NEAR(back[k].y, grid[k].y, 1e-6);
    EXPECT_EQ(back[k].z, grid[k].z);
  }
}

TEST(Crs, TransformFailureNamesThePoint) {
  const std::string wgs84 = tinopt::crs_from_user_input("EPSG:4326");
  const std::string utm = tinopt::crs_from_user_input("EPSG:32632");
  std::vector<Vec3> p = {{9, 45, 0}, {9, 95, 0}};  // latitude 95: no such place
  EXPECT_THAT(error_of([&] { tinopt::transform_points(p, wgs84, utm); }), HasSubstr("point 1 (9, 95, 0)"));
}

// ---- metric_frame.h

std::vector<Vec3> lonlat_grid(double lon0, double lon1, double lat0, double lat1, int n = 30) {
  std::vector<Vec3> g;
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j <= n; ++j) {
      double lon = lon0 + (lon1 - lon0) * i / n;
      if (lon >= 180) lon -= 360;
      g.push_back({lon, lat0 + (lat1 - lat0) * j / n, 10.0 * j});
    }
  return g;
}

// lon/lat (WGS 84) -> the projection given as a PROJ string, by PROJ through GDAL: an implementation
// independent of the metric frame's GeographicLib (the two agree to 10 nm on the grids below).
std::vector<Vec3> proj_forward(const std::string& proj, const std::vector<Vec3>& lonlat) {
  OGRSpatialReference from, to;
  EXPECT_EQ(from.SetWellKnownGeogCS("WGS84"), OGRERR_NONE);
  EXPECT_EQ(to.importFromProj4(proj.c_str()), OGRERR_NONE) << proj;
  from.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  to.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  std::unique_ptr<OGRCoordinateTransformation> ct(OGRCreateCoordinateTransformation(&from, &to));
  std::vector<Vec3> out = lonlat;
  if (!ct) {
    ADD_FAILURE() << "no transformation to " << proj;
    return out;
  }
  for (Vec3& p : out) EXPECT_TRUE(ct->Transform(1, &p.x, &p.y)) << p.x << " " << p.y;
  return out;
}

// Max round-trip error, in metres, of to_metric then from_metric.
double round_trip_error(const MetricFrame& f, const std::vector<Vec3>& lonlat) {
  std::vector<Vec3> p = lonlat;
  tinopt::to_metric(f, p);
  tinopt::from_metric(f, p);
  double worst = 0;
  for (std::size_t k = 0; k < p.size(); ++k) {
    const double dlon = std::remainder(p[k].x - lonlat[k].x, 360.0) * std::cos(lonlat[k].y * M_PI / 180);
    worst = std::max({worst, std::abs(dlon) * kDegToM, std::abs(p[k].y - lonlat[k].y) * kDegToM,
                      std::abs(p[k].z - lonlat[k].z)});
  }
  return worst;
}

TEST(MetricFrame, UtmZone32MatchesGeographicLib) {
  const auto g = lonlat_grid(6.2, 11.8, 47, 55);
  const MetricFrame f = tinopt::metric_frame_for(g);
  EXPECT_EQ(f.kind, MetricFrame::Kind::Utm);
  EXPECT_EQ(tinopt::describe(f), "UTM zone 32N");
  EXPECT_LT(round_trip_error(f, g), 1e-6);
  std::vector<Vec3> p = g;
  tinopt::to_metric(f, p);
  for (std::size_t k = 0; k < g.size(); ++k) {
    int zone = 0;
    bool northp = false;
    double x = 0, y = 0;
    GeographicLib::UTMUPS::Forward(g[k].y, g[k].x, zone, northp, x, y, 32);
    EXPECT_NEAR(p[k].x, x, 1e-9);
    EXPECT_NEAR(p[k].y, y, 1e-9);
    EXPECT_EQ(p[k].z, g[k].z);
  }
}

TEST(MetricFrame, FixedZoneAcrossTheEquatorAndZoneBorder) {
  // Centre at 9.5°E, 0.5°S: zone 32 south for every point, no jump at the equator or at 12°E.
  const auto g = lonlat_grid(7, 12.5, -3, 2);
  const MetricFrame f = tinopt::metric_frame_for(g);
  EXPECT_EQ(tinopt::describe(f), "UTM zone 32S");
  std::vector<Vec3> p = g;
  tinopt::to_metric(f, p);
  auto [lo, hi] = std::minmax_element(p.begin(), p.end(), [](Vec3 a, Vec3 b) { return a.y < b.y; });
  EXPECT_NEAR(hi->y - lo->y, 5 * kDegToM, 0.01 * 5 * kDegToM);  // continuous: about 5° of latitude
  EXPECT_LT(round_trip_error(f, g), 1e-6);
}

TEST(MetricFrame, AntimeridianIsOneNarrowBand) {
  const auto g = lonlat_grid(179.2, 180.8, -18, -16);  // 179.2°E .. 179.2°W (Fiji)
  const MetricFrame f = tinopt::metric_frame_for(g);
  EXPECT_EQ(f.kind, MetricFrame::Kind::Utm);
  EXPECT_TRUE(f.zone == 60 || f.zone == 1) << tinopt::describe(f);
  EXPECT_FALSE(f.northp);
  std::vector<Vec3> p = g;
  tinopt::to_metric(f, p);
  auto [lo, hi] = std::minmax_element(p.begin(), p.end(), [](Vec3 a, Vec3 b) { return a.x < b.x; });
  EXPECT_LT(hi->x - lo->x, 1.7 * kDegToM);  // 1.6° wide, not 358°
  EXPECT_LT(round_trip_error(f, g), 1e-6);
}

TEST(MetricFrame, WideDataGetsALocalTransverseMercator) {
  const auto g = lonlat_grid(0, 20, 40, 50);
  const MetricFrame f = tinopt::metric_frame_for(g);
  EXPECT_EQ(f.kind, MetricFrame::Kind::TransverseMercator);
  EXPECT_NEAR(f.lon0, 10, 1e-12);
  EXPECT_EQ(tinopt::describe(f), "transverse Mercator at lon0 10");
  EXPECT_LT(round_trip_error(f, g), 1e-6);
  // Against PROJ's transverse Mercator (Poder/Engsager) at lon0 10, k0 1, no false easting or northing.
  std::vector<Vec3> p = g;
  tinopt::to_metric(f, p);
  const std::vector<Vec3> want = proj_forward("+proj=tmerc +lat_0=0 +lon_0=10 +k=1 +x_0=0 +y_0=0 +datum=WGS84", g);
  for (std::size_t k = 0; k < g.size(); ++k) {
    EXPECT_NEAR(p[k].x, want[k].x, 1e-6) << g[k].x << " " << g[k].y;
    EXPECT_NEAR(p[k].y, want[k].y, 1e-6) << g[k].x << " " << g[k].y;
    EXPECT_EQ(p[k].z, g[k].z);
  }
}

TEST(MetricFrame, PolarCapGetsUps) {
  const auto north = lonlat_grid(-180, 179, 84.5, 89.9);
  const MetricFrame f = tinopt::metric_frame_for(north);
  EXPECT_EQ(tinopt::describe(f), "UPS north");
  EXPECT_LT(round_trip_error(f, north), 1e-6);
  std::vector<Vec3> p = north;
  tinopt::to_metric(f, p);
  for (std::size_t k = 0; k < p.size(); ++k) {
    int zone = -1;
    bool northp = false;
    double x = 0, y = 0;
    GeographicLib::UTMUPS::Forward(north[k].y, north[k].x, zone, northp, x, y, GeographicLib::UTMUPS::UPS);
    EXPECT_NEAR(p[k].x, x, 1e-9);
    EXPECT_NEAR(p[k].y, y, 1e-9);
  }
  // Antarctica, centre below 80°S.
  const auto south = lonlat_grid(0, 90, -88, -81);
  const MetricFrame s = tinopt::metric_frame_for(south);
  EXPECT_EQ(tinopt::describe(s), "UPS south");
  EXPECT_LT(round_trip_error(s, south), 1e-6);
  // Against PROJ's polar stereographic with UPS south's parameters (EPSG:32761: k0 0.994, 2000 km false E/N).
  p = south;
  tinopt::to_metric(s, p);
  const std::vector<Vec3> want =
      proj_forward("+proj=stere +lat_0=-90 +lon_0=0 +k=0.994 +x_0=2000000 +y_0=2000000 +datum=WGS84", south);
  for (std::size_t k = 0; k < p.size(); ++k) {
    EXPECT_NEAR(p[k].x, want[k].x, 1e-6) << south[k].x << " " << south[k].y;
    EXPECT_NEAR(p[k].y, want[k].y, 1e-6) << south[k].x << " " << south[k].y;
  }
  // Wide in one hemisphere (Canada, 80° of longitude): polar stereographic too.
  EXPECT_EQ(tinopt::describe(tinopt::metric_frame_for(lonlat_grid(-140, -60, 45, 70))), "UPS north");
}

// The extent that tiles plan gathers file by file gives the frame of all points at once: kind, zone,
// hemisphere and the transverse Mercator's central meridian, which is the middle of the shortest arc of
// longitude holding the points (here found by sorting them and taking the widest gap between neighbours).
TEST(MetricFrame, AnExtentGatheredInPartsGivesTheFrameOfAllThePoints) {
  tinopt::Rng rng(11);
  auto scatter = [&](double lon0, double lon1, double lat0, double lat1, int n) {
    std::vector<Vec3> p;
    for (int k = 0; k < n; ++k) {
      double lon = lon0 + (lon1 - lon0) * rng.uniform();
      if (lon >= 180) lon -= 360;
      p.push_back({lon, lat0 + (lat1 - lat0) * rng.uniform(), 0});
    }
    return p;
  };
  const std::vector<std::vector<Vec3>> sets = {
      scatter(11.95, 12.1, 48, 48.1, 500),      // across the border of zones 32 and 33
      scatter(178.5, 184.5, -20, -15, 500),     // across the antimeridian, just wider than a zone: TM
      scatter(3.3, 21.7, 40, 50, 500),          // wide: TM
      scatter(-179.9, 179.9, 84.5, 89.5, 500),  // polar cap: UPS
  };
  for (const std::vector<Vec3>& all : sets) {
    const MetricFrame whole = tinopt::metric_frame_for(all);
    // In three parts, the last first.
    tinopt::LonLatExtent parts;
    parts.add(std::vector<Vec3>(all.begin() + 400, all.end()));
    parts.add(std::vector<Vec3>(all.begin(), all.begin() + 150));
    parts.add(std::vector<Vec3>(all.begin() + 150, all.begin() + 400));
    const MetricFrame f = parts.frame();
    SCOPED_TRACE(tinopt::describe(whole));
    EXPECT_EQ(f.kind, whole.kind);
    EXPECT_EQ(f.zone, whole.zone);
    EXPECT_EQ(f.northp, whole.northp);
    EXPECT_EQ(f.lon0, whole.lon0);  // bit for bit
    if (whole.kind != MetricFrame::Kind::TransverseMercator) continue;
    std::vector<double> lon;
    for (const Vec3& v : all) lon.push_back(std::fmod(v.x + 540.0, 360.0) - 180.0);
    std::sort(lon.begin(), lon.end());
    double gap = lon.front() + 360 - lon.back(), east = lon.back();  // the gap across the antimeridian
    for (std::size_t k = 1; k < lon.size(); ++k)
      if (lon[k] - lon[k - 1] > gap) gap = lon[k] - lon[k - 1], east = lon[k - 1];
    const double middle = std::remainder(east - (360 - gap) / 2, 360.0);
    EXPECT_NEAR(std::remainder(whole.lon0 - middle, 360.0), 0, 1e-9) << whole.lon0 << " vs " << middle;
  }
  EXPECT_EQ(tinopt::describe(tinopt::metric_frame_for(sets[0])), "UTM zone 33N");
  EXPECT_THAT(error_of([] {
                tinopt::LonLatExtent x;
                x.add({{9, 48, 0}, {9, 48.1, 0}, {9, 93, 0}}, "b.xyz: point");
              }),
              HasSubstr("b.xyz: point 2 (9, 93) is not a longitude/latitude"));
  EXPECT_THAT(error_of([] { tinopt::LonLatExtent{}.frame(); }), HasSubstr("no points"));
}

TEST(MetricFrame, ZScaleAndRefusals) {
  auto g = lonlat_grid(9, 9.1, 48, 48.1, 3);
  MetricFrame f = tinopt::metric_frame_for(g);
  f.z_scale = kUsFoot;
  std::vector<Vec3> p = g;
  tinopt::to_metric(f, p);
  EXPECT_DOUBLE_EQ(p[5].z, g[5].z * kUsFoot);
  tinopt::from_metric(f, p);
  EXPECT_NEAR(p[5].z, g[5].z, 1e-12);
  EXPECT_THAT(error_of([] { tinopt::metric_frame_for({{0, 91, 0}}); }), HasSubstr("point 0 (0, 91)"));
  EXPECT_THAT(error_of([] { tinopt::metric_frame_for(lonlat_grid(-50, 50, -10, 10)); }),
              HasSubstr("both hemispheres"));
}

// Arrays of kTwoThreadItems points or more are projected in two halves on two threads: the same bits as
// one point at a time, both ways, in every kind of frame.
TEST(MetricFrame, TwoThreadsGiveTheBitsOfOne) {
  for (const auto& g : {lonlat_grid(6.2, 11.8, 47, 55, 320), lonlat_grid(0, 20, 40, 50, 320),
                        lonlat_grid(-180, 179, 85, 89, 320)}) {
    ASSERT_TRUE(tinopt::worth_two_threads(g.size()));
    const MetricFrame f = tinopt::metric_frame_for(g);
    std::vector<Vec3> p = g;
    tinopt::to_metric(f, p);
    std::vector<Vec3> back = p;
    tinopt::from_metric(f, back);
    for (std::size_t k = 0; k < g.size(); ++k) {
      const Vec3 one = tinopt::to_metric(f, g[k]), one_back = tinopt::from_metric(f, one);
      ASSERT_TRUE(p[k] == one) << tinopt::describe(f) << ", point " << k;
      ASSERT_TRUE(back[k] == one_back) << tinopt::describe(f) << ", point " << k;
    }
  }
}

// ---- geodesic.h

TEST(Geodesic, OneDegreeCellAtTheEquator) {
  // Four corners: the top edge is a geodesic, which bulges poleward of the parallel.
  const double cell = tinopt::geodesic_polygon_area({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}});
  EXPECT_NEAR(cell, 12308778361.0, 1.0);  // GeographicLib's published figure for this cell
  // With the parallel densified, the area of the lat/lon cell from the ellipsoid's authalic formula.
  const double a = 6378137.0, f = 1 / 298.257223563, b = a * (1 - f), e2 = f * (2 - f), e = std::sqrt(e2);
  auto q = [&](double phi) {
    const double s = std::sin(phi);
    return s / (1 - e2 * s * s) - std::log((1 - e * s) / (1 + e * s)) / (2 * e);
  };
  const double formula = b * b / 2 * (q(M_PI / 180) - q(0)) * (M_PI / 180);
  std::vector<Vec3> ring = {{0, 0, 0}, {1, 0, 0}};
  for (int i = 0; i <= 1000; ++i) ring.push_back({1 - i / 1000.0, 1, 0});
  EXPECT_NEAR(tinopt::geodesic_polygon_area(ring), formula, 2.0);
  // Orientation does not matter.
  std::reverse(ring.begin(), ring.end());
  EXPECT_NEAR(tinopt::geodesic_polygon_area(ring), formula, 2.0);
}

TEST(Geodesic, Lengths) {
  // One degree along the equator (a geodesic): a·π/180.
  EXPECT_NEAR(tinopt::geodesic_length({{0, 0, 0}, {0.5, 0, 0}, {1, 0, 0}}), 6378137.0 * M_PI / 180, 1e-6);
  // Equator to pole along a meridian: the WGS 84 quarter meridian, 10 001 965.729 m.
  EXPECT_NEAR(tinopt::geodesic_length({{30, 0, 0}, {30, 90, 0}}), 10001965.729, 1e-3);
}

// A right-angled tilted triangle: A, B east of A, C north of A; z rises by `slope` per metre eastwards.
tinopt::Tin tilted_triangle(double lon, double lat, double slope) {
  const double d = 0.001;
  const double ab = tinopt::geodesic_length({{lon, lat, 0}, {lon + d, lat, 0}});
  return tinopt::test::make_tin({{lon, lat, 0}, {lon + d, lat, slope * ab}, {lon, lat + d, 0}}, {{0, 1, 2}});
}

TEST(Geodesic, TinAreasAndSlopeFactor) {
  for (const double lat : {48.0, 85.0, -70.0}) {  // UTM, UPS (point scale 0.995), UTM south
    const tinopt::Tin tin = tilted_triangle(9.3, lat, 0.75);
    const auto areas = tinopt::geodesic_tin_areas(tin);
    EXPECT_NEAR(areas.xy_area, tinopt::geodesic_polygon_area(tin.vertices), 1e-6 * areas.xy_area) << lat;
    EXPECT_NEAR(areas.surface_area / areas.xy_area, 1.25, 2e-5) << lat;  // sqrt(1 + 0.75²)
  }
  // z in US survey feet: a rise of slope·ab metres is slope·ab/ft feet.
  tinopt::Tin tin = tilted_triangle(9.3, 48, 0.75);
  for (Vec3& v : tin.vertices) v.z /= kUsFoot;
  const auto areas = tinopt::geodesic_tin_areas(tin, kUsFoot);
  EXPECT_NEAR(areas.surface_area / areas.xy_area, 1.25, 2e-5);
}

TEST(Geodesic, TinAreasAreTheExactSumsOfTheTrianglesInAnyOrder) {
  // 224 x 224 cells of 1e-4 degrees, two triangles each: above the size that splits over two threads.
  constexpr int kCells = 224;
  tinopt::Tin tin;
  for (int j = 0; j <= kCells; ++j)
    for (int i = 0; i <= kCells; ++i)
      tin.vertices.push_back({9.0 + 1e-4 * i, 48.0 + 1e-4 * j, 300 + 20 * std::sin(0.05 * i) * std::cos(0.07 * j)});
  auto id = [](int i, int j) { return static_cast<tinopt::Index>(j * (kCells + 1) + i); };
  for (int j = 0; j < kCells; ++j)
    for (int i = 0; i < kCells; ++i) {
      tin.triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      tin.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  ASSERT_TRUE(tinopt::worth_two_threads(tin.triangles.size()));
  const auto areas = tinopt::geodesic_tin_areas(tin);
  tinopt::ExactSum plan;
  for (const tinopt::Triangle& t : tin.triangles)
    plan.add(tinopt::geodesic_polygon_area({tin.vertices[t[0]], tin.vertices[t[1]], tin.vertices[t[2]]}));
  EXPECT_EQ(areas.xy_area, plan.value());  // every triangle once, from both halves
  EXPECT_GT(areas.surface_area, areas.xy_area);
  // Shuffled, the halves hold other triangles: the same bits.
  tinopt::Tin shuffled = tin;
  tinopt::Rng rng(5);
  for (std::size_t k = shuffled.triangles.size() - 1; k > 0; --k)
    std::swap(shuffled.triangles[k], shuffled.triangles[rng.next() % (k + 1)]);
  const auto again = tinopt::geodesic_tin_areas(shuffled);
  EXPECT_EQ(again.xy_area, areas.xy_area);
  EXPECT_EQ(again.surface_area, areas.surface_area);
}

// ---- frame.h and the CLI

std::vector<Vec3> random_lonlat(std::size_t n, std::uint64_t seed) {
  tinopt::Rng rng(seed);
  std::vector<Vec3> p(n);
  for (Vec3& v : p) v = {rng.uniform(9.0, 9.2), rng.uniform(48.0, 48.15), rng.uniform(300, 400)};
  return p;
}

std::set<std::array<tinopt::Index, 3>> triangle_set(const tinopt::Tin& tin) {
  std::set<std::array<tinopt::Index, 3>> s;
  for (tinopt::Triangle t : tin.triangles) {
    std::rotate(t.begin(), std::min_element(t.begin(), t.end()), t.end());
    s.insert(t);
  }
  return s;
}

TEST(Frame, PrepareAndRestoreLonLat) {
  const std::string wgs84 = tinopt::crs_from_user_input("EPSG:4326");
  const auto original = random_lonlat(200, 3);
  std::vector<Vec3> p = original;
  const tinopt::GeometryFrame frame = tinopt::prepare_for_geometry(p, wgs84);
  EXPECT_TRUE(frame.geographic);
  EXPECT_EQ(frame.note, "lon/lat: triangulated in UTM zone 32N");
  EXPECT_GT(p[0].x, 400000);  // metres now
  tinopt::Tin tin;
  tin.vertices = p;
  tinopt::restore(frame, tin);
  EXPECT_EQ(tin.crs, wgs84);
  for (std::size_t k = 0; k < p.size(); ++k) {
    EXPECT_NEAR(tin.vertices[k].x, original[k].x, 1e-11);
    EXPECT_NEAR(tin.vertices[k].y, original[k].y, 1e-11);
  }
}

TEST(Frame, ProjectedFeetScaleZ) {
  const std::string crs = tinopt::crs_from_user_input("EPSG:26915+6360");
  std::vector<Vec3> p = {{500000, 4000000, 100}};
  const tinopt::GeometryFrame frame = tinopt::prepare_for_geometry(p, crs);
  EXPECT_FALSE(frame.geographic);
  EXPECT_NEAR(frame.z_scale, kUsFoot, 1e-15);
  EXPECT_NEAR(p[0].z, 100 * kUsFoot, 1e-12);
  EXPECT_THAT(frame.units_note, HasSubstr("0.3048006096 m"));
}

TEST(Frame, CliLonLatCsvKeepsTheInputCoordinatesAndUtmConnectivity) {
  TempDir tmp;
  const auto pts = random_lonlat(300, 11);
  std::string csv = "lon,lat,z\n";
  char line[128];
  for (const Vec3& v : pts) {
    std::snprintf(line, sizeof line, "%.17g,%.17g,%.17g\n", v.x, v.y, v.z);
    csv += line;
  }
  tinopt::test::write_file(tmp / "pts.csv", csv);
  auto r = tinopt::test::run_tinopt("triangulate '" + tmp / "pts.csv" + "' --crs EPSG:4326 -o '" + tmp / "ll.ply" + "'",
                                    tmp);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_THAT(r.err, HasSubstr("tinopt: lon/lat: triangulated in UTM zone 32N"));
  const tinopt::Tin ll = tinopt::read_tin(tmp / "ll.ply");
  ASSERT_EQ(ll.vertices.size(), pts.size());
  for (std::size_t k = 0; k < pts.size(); ++k) EXPECT_EQ(ll.vertices[k], pts[k]) << k;  // bit for bit
  EXPECT_TRUE(tinopt::crs_is_geographic(ll.crs));
  // The same points projected to UTM 32N independently (GeographicLib) give the same triangles.
  std::vector<Vec3> utm = pts;
  for (Vec3& v : utm) {
    int zone = 0;
    bool northp = false;
    GeographicLib::UTMUPS::Forward(v.y, v.x, zone, northp, v.x, v.y, 32);
  }
  const tinopt::Tin expected = tinopt::triangulate(utm).tin;
  EXPECT_EQ(triangle_set(ll), triangle_set(expected));

  // --t_srs: the vertices come out in UTM metres.
  r = tinopt::test::run_tinopt("triangulate '" + tmp / "pts.csv" + "' --crs EPSG:4326 --t_srs EPSG:32632 -o '" +
                                   tmp / "utm.ply" + "'",
                               tmp);
  ASSERT_EQ(r.status, 0) << r.err;
  const tinopt::Tin out = tinopt::read_tin(tmp / "utm.ply");
  EXPECT_THAT(tinopt::crs_name(out.crs), HasSubstr("UTM zone 32N"));
  ASSERT_EQ(out.vertices.size(), utm.size());
  for (std::size_t k = 0; k < utm.size(); ++k) {
    EXPECT_NEAR(out.vertices[k].x, utm[k].x, 1e-6);
    EXPECT_NEAR(out.vertices[k].y, utm[k].y, 1e-6);
  }
  EXPECT_EQ(triangle_set(out), triangle_set(expected));

  // stats: true square metres for the lon/lat TIN, close to the UTM TIN's (UTM's area scale is within 0.1 %).
  r = tinopt::test::run_tinopt("stats --json '" + tmp / "ll.ply" + "'", tmp);
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_TRUE(j.contains("metres"));
  r = tinopt::test::run_tinopt("stats --json '" + tmp / "utm.ply" + "'", tmp);
  const auto ju = nlohmann::json::parse(r.out);
  EXPECT_FALSE(ju.contains("metres"));
  EXPECT_NEAR(j["metres"]["xy_area"].get<double>(), ju["xy_area"].get<double>(), 1e-3 * ju["xy_area"].get<double>());
  EXPECT_GT(j["metres"]["surface_area"].get<double>(), j["metres"]["xy_area"].get<double>());
}

TEST(Frame, CliStatsInUsFeet) {
  TempDir tmp;
  tinopt::Tin tin = tinopt::test::random_terrain(50, 4);
  tin.crs = tinopt::crs_from_user_input("EPSG:2263");  // ftUS both ways (no vertical CRS: z in the same unit)
  tinopt::write_tin(tin, tmp / "ft.ply");
  auto r = tinopt::test::run_tinopt("stats --json '" + tmp / "ft.ply" + "'", tmp);
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_TRUE(j.contains("metres"));
  EXPECT_NEAR(j["metres"]["xy_area"].get<double>(), j["xy_area"].get<double>() * kUsFoot * kUsFoot,
              1e-9 * j["metres"]["xy_area"].get<double>());
  r = tinopt::test::run_tinopt("stats '" + tmp / "ft.ply" + "'", tmp);
  EXPECT_THAT(r.out, HasSubstr("xy area m2"));
}

}  // namespace
