// Analytic test terrains: exact height functions z(x, y) with sharp creases, and their point samplings.
//
// Two terrains, both height fields over an axis-aligned rectangular extent whose lower-left corner is
// (origin_x, origin_y) in world coordinates (UTM-like by default; set the origin to 0 for local work):
//  - road: a rolling hillside with a straight, oblique road cut into it (flat strip, 1:1.5 embankments
//    in cut and in fill); creases at both road edges and where each embankment meets the hillside.
//  - roof: an equal-pitch hip roof (or, with half_length == half_width, a square pyramid) rising from a
//    flat ground plane; every facet is planar, so some triangulation of the samples is exact.
// The samplings are what the paper assumes: random points plus points on every crease line, with
// the exact z of the height function at the stored (already rounded) x, y. Everything is deterministic
// across platforms (own RNG, no std distributions). testdata/README.md documents the formulas.
#pragma once
#include <cstddef>
#include <cstdint>
#include <functional>
#include <vector>

#include "core/rng.h"
#include "core/vec3.h"

namespace tinopt::terrains {

// ---------------------------------------------------------------------------------------------------
// Deterministic RNG: the project's xoshiro256** seeded by splitmix64 (src/core/rng.h).
using Rng = tinopt::Rng;

// ---------------------------------------------------------------------------------------------------
// Common value types.

// World-coordinate rectangle [x0, x1] x [y0, y1] (bounds computed as origin + size in doubles).
struct Extent {
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0;
};
bool contains(const Extent& e, double x, double y);  // closed rectangle

struct SampleParams {
  std::uint64_t seed = 1;
  std::size_t n_random = 4500;    // random points, uniform over the extent (exactly this many are kept)
  double crease_spacing = 3.0;    // metres between points along each crease line (at most)
  double boundary_spacing = 5.0;  // metres between points along the extent boundary; corners always
  double min_separation = 0.1;    // no two points closer in XY; random points this far from creases
};

// The samplings of the files in testdata/ (with RoadParams{} and RoofParams{}).
inline constexpr SampleParams kRoadSampling{1, 4500, 3.0, 5.0, 0.1};
inline constexpr SampleParams kRoofSampling{2, 1200, 3.0, 10.0, 0.1};

// ---------------------------------------------------------------------------------------------------
// Road terrain.
//
// Local coordinates u = x - origin_x, v = y - origin_y in [0, size]. The centreline passes through
// the extent centre shifted by `offset` along the road normal; its direction t = (sin a, cos a) is
// `angle_deg` clockwise from +y, the normal n = (cos a, -sin a) points to the right of t.
// Station s = t.(p - p0), signed offset d = n.(p - p0), road level r(s) = level + grade * s.
// z = z_scale * clamp(hill(u, v), r - e, r + e), e = max(0, |d| - width/2) / side_slope:
// flat across the road, cut (slope 1/side_slope down to the road) where the hill is above it,
// fill where the hill is below.

struct RoadParams {
  double origin_x = 500000.0, origin_y = 5400000.0;  // world position of local (0, 0)
  double size_x = 200.0, size_y = 200.0;             // extent in metres
  double angle_deg = 25.0;    // road direction, clockwise from +y towards +x
  double offset = 8.0;        // centreline distance from the extent centre, along the normal n
  double width = 10.0;        // flat strip
  double side_slope = 1.5;    // horizontal run per unit rise of the embankments (1:1.5)
  double level = 101.3;       // road height at station 0 (before z_scale)
  double grade = 0.03;        // longitudinal rise per metre along t
  double z_scale = 1.0;       // every z is multiplied by this (0.1 = the "gentle road")
};

struct RoadCoords {
  double s = 0;  // station along the centreline, 0 at p0
  double d = 0;  // signed offset from the centreline, > 0 to the right
};

Extent extent(const RoadParams& p);
double road_height(const RoadParams& p, double x, double y);  // the ground truth
double hill_height(const RoadParams& p, double x, double y);  // the hillside before the road (z_scale'd)
double road_level(const RoadParams& p, double s);              // centreline height (z_scale'd)
RoadCoords road_coords(const RoadParams& p, double x, double y);
Vec3 road_point(const RoadParams& p, double s, double d);  // world x, y of (s, d) and road_height there

// |d| > width/2 at which the embankment on `side` (+1 right, -1 left) meets the hillside at station s
// (width/2 where the hill is exactly at road level there). Unique: the hill's slope is far below 1/1.5.
double embankment_offset(const RoadParams& p, double s, int side);

// > 0 where the hill is above the road at the edge on `side` (cut), < 0 in fill (before z_scale).
double cut_depth(const RoadParams& p, double s, int side);

enum class RoadCrease { LeftEdge, RightEdge, LeftEmbankment, RightEmbankment };
struct RoadCreaseLine {
  RoadCrease kind;
  std::vector<Vec3> points;  // polyline in world coordinates, from boundary to boundary, exact z
};
// The four crease lines clipped to the extent, sampled at equal stations no more than `spacing`
// apart, both ends on the extent boundary.
std::vector<RoadCreaseLine> road_crease_lines(const RoadParams& p, double spacing);

// XY distance to the nearest crease line. Exact for road edges; for the embankment lines it is
// measured along the road normal (>= the Euclidean distance, within 2 %: they run within 8 deg of the road).
double distance_to_crease(const RoadParams& p, double x, double y);

// Extent corners, crease lines, boundary points, then n_random random points; no two closer than
// min_separation, no embankment point that close to the road edge, no random point that close to a
// crease; all z = road_height at the stored x, y.
std::vector<Vec3> sample_road(const RoadParams& p, const SampleParams& s = kRoadSampling);

// The benchmarks' large road (make_testdata --road N): testdata/road.xyz's density and crease sampling over
// a square grown to hold about n random points.
struct BigRoad {
  RoadParams road;
  SampleParams sampling;
};
BigRoad big_road(std::size_t n);

// The hillside alone (no road: a smooth surface), as the benchmarks sample it: a ring of 41 points per
// side on the extent boundary plus 4500 random points (fixed seed), or a DEM-like 4 m grid.
std::vector<Vec3> sample_hill(const RoadParams& p, bool grid);

// ---------------------------------------------------------------------------------------------------
// Roof terrain.
//
// Footprint rectangle centred at local (centre_x, centre_y), its long axis `angle_deg` counter-
// clockwise from +x; in footprint coordinates (a along the axis, b across):
// z = ground + height / half_width * max(0, min(half_length - |a|, half_width - |b|)).
// Facets: ground outside, two trapezoids (sides), two triangles (ends); creases: ridge, 4 hips, 4 eaves.

struct RoofParams {
  double origin_x = 500000.0, origin_y = 5400000.0;
  double size_x = 120.0, size_y = 120.0;
  double centre_x = 60.0, centre_y = 60.0;  // local
  double half_length = 35.0;  // >= half_width; equal gives a square pyramid (no ridge)
  double half_width = 20.0;
  double height = 12.0;       // ridge above ground
  double ground = 50.0;
  double angle_deg = 30.0;
};

enum class RoofFacet { Ground, SidePos, SideNeg, EndPos, EndNeg };  // SidePos: b > 0; EndPos: a > 0

struct Segment {
  Vec3 a, b;
};

Extent extent(const RoofParams& p);
double roof_height(const RoofParams& p, double x, double y);
RoofFacet roof_facet(const RoofParams& p, double x, double y);  // the facet whose plane gives z there
std::vector<Vec3> roof_corners(const RoofParams& p);            // 4 eave corners, 2 ridge ends (1 apex)
std::vector<Segment> roof_crease_segments(const RoofParams& p);  // ridge (if any), 4 hips, 4 eaves
double distance_to_crease(const RoofParams& p, double x, double y);  // exact XY distance
// Extent corners, roof corners, crease points, boundary points, random points (as sample_road).
std::vector<Vec3> sample_roof(const RoofParams& p, const SampleParams& s = kRoofSampling);

// A town: n x n roofs like `p` on adjacent size_x x size_y cells, the first at p's origin. Broad planar
// facets sampled sparsely, as large as wanted. town_cell is the roof whose cell holds (x, y) (the nearest
// cell outside the town); sample_town samples each cell as sample_roof does, cell k with seed s.seed + k,
// leaving out the points on the cells' borders, which neighbours would share.
RoofParams town_cell(const RoofParams& p, int n, double x, double y);
Extent town_extent(const RoofParams& p, int n);
std::vector<Vec3> sample_town(const RoofParams& p, int n, const SampleParams& s = kRoofSampling);

// ---------------------------------------------------------------------------------------------------
// Terraces: a hillside cut into flat treads and steep risers (rice terraces, vineyards, open-pit benches).
//
// Across-slope coordinate w = (p - origin) . (cos a, sin a) with a = angle_deg counter-clockwise from +x,
// along-slope v perpendicular to it. Period P = tread + riser; in period k = floor(w / P), with
// f = w - k P: z = base + rise (k + clamp((f - tread) / riser, 0, 1)) + grade v. Creases: the foot of
// each riser (f = tread, a valley) and its top (f = 0, a ridge), straight lines along v.
struct TerraceParams {
  double origin_x = 500000.0, origin_y = 5400000.0;
  double size_x = 200.0, size_y = 200.0;
  double angle_deg = 20.0;  // direction of the slope (across the terraces)
  double tread = 14.0;      // flat width
  double riser = 4.0;       // horizontal width of the wall
  double rise = 3.0;        // height of one step
  double base = 200.0;
  double grade = 0.02;      // slope along the terraces
};
Extent extent(const TerraceParams& p);
double terrace_height(const TerraceParams& p, double x, double y);
double distance_to_crease(const TerraceParams& p, double x, double y);  // exact XY distance

// ---------------------------------------------------------------------------------------------------
// Lidar-like samplings: no point placed on a crease, no gap kept around one, no boundary ring; the
// XY rounded to 1 mm as delivered files are, z the exact height at the rounded position.
//  - random: n points uniform over the extent;
//  - jittered: a square grid of about n cells, one point per cell at a uniform offset within the cell
//    (the regular but not exactly gridded spacing of a scanner).
enum class LidarPattern { Random, Jittered };
std::vector<Vec3> sample_lidar(const Extent& e, std::size_t n, LidarPattern pattern, std::uint64_t seed,
                               const std::function<double(double, double)>& height);

}  // namespace tinopt::terrains
