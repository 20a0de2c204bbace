// The measurement behind the default hull-sliver rule (TriangulateOptions::sliver_ratio,
// docs/architecture.md "Hull slivers"): for grids whose true triangles are known (lon/lat DEMs, a rotated
// grid rounded to millimetres) and for scattered data (the analytic terrains, lidar, uniform random points),
// how many boundary triangles each height-over-base threshold removes, and for the grids how far the TIN
// then is from the grid's own 2 (nx - 1)(ny - 1) triangles. Every point stays in the TIN by construction.
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "core/rng.h"
#include "core/validate.h"
#include "crs/crs.h"
#include "crs/frame.h"
#include "io/point_reader.h"
#include "triangulate/delaunay.h"
#include "triangulate/trim.h"

using namespace tinopt;

namespace {

constexpr double kThresholds[] = {1e-5, 1e-4, 1e-3, 1e-2, 3e-2, 1e-1};

void measure(const std::string& name, std::vector<Vec3> points, long expected = -1) {
  TriangulateResult r = triangulate(std::move(points), Constraints{}, {});
  const Tin& tin = r.tin;
  std::size_t boundary = 0;
  double smallest = HUGE_VAL;
  for (std::size_t t = 0; t < tin.triangles.size(); ++t) {
    const double q = hull_sliver_ratio(tin, t);
    if (q == HUGE_VAL) continue;
    ++boundary;
    smallest = std::min(smallest, q);
  }
  std::printf("%-34s %8zu tri %6zu on hull, smallest h/b %.1e", name.c_str(), tin.triangles.size(), boundary, smallest);
  if (expected >= 0) std::printf(", grid %ld", expected);
  std::printf("\n   removed (");
  for (double th : kThresholds) {
    Tin copy = tin;
    const std::size_t n = trim_hull_slivers(copy, th);
    const Validation v = validate(copy);
    std::printf(" %.0e: %zu%s", th, n, v.ok && v.unused_vertices == 0 ? "" : " INVALID");
    if (expected >= 0) std::printf(" [%+ld]", static_cast<long>(copy.triangles.size()) - expected);
  }
  std::printf(" )\n");
}

// An nx × ny lon/lat grid of `step` degrees from (lon0, lat0), moved into its metric frame as run does.
void lonlat_grid(int nx, int ny, double step, double lon0, double lat0) {
  std::vector<Vec3> p;
  for (int r = 0; r < ny; ++r)
    for (int c = 0; c < nx; ++c) p.push_back({lon0 + c * step, lat0 - r * step, 100 + 0.01 * c});
  prepare_for_geometry(p, crs_from_user_input("EPSG:4326"));
  char name[96];
  std::snprintf(name, sizeof name, "lon/lat %dx%d %.2g\" at %g N", nx, ny, step * 3600, lat0);
  measure(name, std::move(p), 2L * (nx - 1) * (ny - 1));
}

}  // namespace

int main() {
  lonlat_grid(403, 344, 1.0 / 1200, 11.0, 47.5);  // the 3″ GeoTIFF
  lonlat_grid(600, 400, 1.0 / 3600, 8.0, 60.0);
  lonlat_grid(200, 200, 1.0 / 1200, 170.0, -40.0);
  {  // a 1 m grid rotated by 30°, coordinates rounded to the millimetre
    std::vector<Vec3> p;
    const double a = std::acos(-1.0) / 6;
    for (int r = 0; r < 300; ++r)
      for (int c = 0; c < 300; ++c)
        p.push_back({std::round((c * std::cos(a) - r * std::sin(a)) * 1000) / 1000 + 500000,
                     std::round((c * std::sin(a) + r * std::cos(a)) * 1000) / 1000 + 5400000, 0});
    measure("rotated 1 m grid 300x300, mm", std::move(p), 2L * 299 * 299);
  }
  for (const char* f : {"testdata/road.xyz", "testdata/roof.xyz", "../shared/data/las/simple.las",
                        "../shared/data/las/file_with_both_wkt_and_geotiff_vlrs.las", "../shared/data/las/simple1_4.las"}) {
    try {
      PointCloud c = read_points({f}, {});
      prepare_for_geometry(c.points, c.crs);
      measure(f, std::move(c.points));
    } catch (const std::exception& e) {
      std::printf("%s: %s\n", f, e.what());
    }
  }
  Rng rng(7);
  std::vector<Vec3> p(100000);
  for (Vec3& v : p) v = {rng.uniform(0, 1000), rng.uniform(0, 1000), 0};
  measure("uniform random 100k in a square", std::move(p));
}
