// Contours: exact positions on planes and pyramids, and validity on data whose heights sit on the levels
// (vertices at the level, flat triangles at the level), checked against independent computations.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <numeric>
#include <set>
#include <tuple>

#include "contour/contour.h"
#include "contour/contour_simplify.h"
#include "triangulate/delaunay.h"
#include "core/error.h"
#include "core/fork_join.h"
#include "test_util.h"
#include "mesh_fixtures.h"
#include "core/tin.h"
#include "io/tin_io.h"

namespace tinopt {
namespace {

using HeightFn = std::function<double(double, double)>;

ContourLevels every(double interval, double offset = 0) {
  ContourLevels s;
  s.interval = interval;
  s.offset = offset;
  return s;
}

// (nx+1) x (ny+1) grid of unit cells from (x0, y0); each cell split along the diagonal `diag(i, j)` picks
// (true: lower-left to upper-right).
Tin grid_tin(int nx, int ny, double x0, double y0, const HeightFn& f,
             const std::function<bool(int, int)>& diag = [](int, int) { return true; }) {
  Tin tin;
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) tin.vertices.push_back({x0 + i, y0 + j, f(x0 + i, y0 + j)});
  auto v = [&](int i, int j) { return static_cast<Index>(j * (nx + 1) + i); };
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      if (diag(i, j)) {
        tin.triangles.push_back({v(i, j), v(i + 1, j), v(i + 1, j + 1)});
        tin.triangles.push_back({v(i, j), v(i + 1, j + 1), v(i, j + 1)});
      } else {
        tin.triangles.push_back({v(i, j), v(i + 1, j), v(i, j + 1)});
        tin.triangles.push_back({v(i + 1, j), v(i + 1, j + 1), v(i, j + 1)});
      }
    }
  build_neighbours(tin);
  return tin;
}

Tin random_tin(std::size_t n, std::uint64_t seed, const HeightFn& f) {
  std::vector<Vec3> p = test::random_points(n, seed);
  for (Vec3& q : p) q.z = f(q.x, q.y);
  return triangulate(p).tin;
}

double seg_length(Vec3 a, Vec3 b) { return std::hypot(b.x - a.x, b.y - a.y); }

double line_length(const ContourLine& l) {
  double s = 0;
  for (std::size_t i = 1; i < l.points.size(); ++i) s += seg_length(l.points[i - 1], l.points[i]);
  return s;
}

// Distance from p to segment ab in XY.
double dist_to_segment(Vec3 p, Vec3 a, Vec3 b) {
  const double dx = b.x - a.x, dy = b.y - a.y, l2 = dx * dx + dy * dy;
  double t = l2 > 0 ? ((p.x - a.x) * dx + (p.y - a.y) * dy) / l2 : 0;
  t = std::clamp(t, 0.0, 1.0);
  return std::hypot(p.x - (a.x + t * dx), p.y - (a.y + t * dy));
}

bool on_boundary(const Tin& tin, Vec3 p, double tol) {
  for (std::size_t t = 0; t < tin.triangles.size(); ++t)
    for (int i = 0; i < 3; ++i)
      if (tin.neighbours[t][i] == kNone &&
          dist_to_segment(p, tin.vertices[tin.triangles[t][next3(i)]], tin.vertices[tin.triangles[t][prev3(i)]]) <= tol)
        return true;
  return false;
}

// ---- An independent segment extraction: per triangle, per level, written out in full here ----------

struct RefSegment {
  Vec3 a, b;                               // a -> b, high side on the right
  std::pair<Index, Index> ea, eb;          // the crossed edges as sorted vertex pairs
};

Vec3 ref_crossing(const Tin& tin, Index u, Index w, double level) {
  Vec3 lo = tin.vertices[u], hi = tin.vertices[w];
  if (lo.z >= level) std::swap(lo, hi);
  if (hi.z == level) return hi;
  const double f = (level - lo.z) / (hi.z - lo.z);
  return {lo.x + f * (hi.x - lo.x), lo.y + f * (hi.y - lo.y), level};
}

std::vector<RefSegment> ref_segments(const Tin& tin, double level) {
  std::vector<RefSegment> out;
  for (const Triangle& t : tin.triangles) {
    std::vector<std::pair<Index, Index>> crossed;  // edges in CCW order a->b, b->c, c->a with low != high
    for (int i = 0; i < 3; ++i) {
      const Index u = t[i], w = t[(i + 1) % 3];
      if ((tin.vertices[u].z >= level) != (tin.vertices[w].z >= level)) crossed.push_back({u, w});
    }
    if (crossed.empty()) continue;
    EXPECT_EQ(crossed.size(), 2u);
    if (crossed.size() != 2) continue;
    Vec3 p = ref_crossing(tin, crossed[0].first, crossed[0].second, level);
    Vec3 q = ref_crossing(tin, crossed[1].first, crossed[1].second, level);
    auto key = [](std::pair<Index, Index> e) {
      return std::pair<Index, Index>(std::min(e.first, e.second), std::max(e.first, e.second));
    };
    RefSegment s{p, q, key(crossed[0]), key(crossed[1])};
    // Orient by the plane of the triangle: the point just right of the midpoint must be higher.
    const Vec3 A = tin.vertices[t[0]], B = tin.vertices[t[1]], C = tin.vertices[t[2]];
    const Vec3 n = cross(B - A, C - A);  // z = A.z - (n.x (x - A.x) + n.y (y - A.y)) / n.z
    const double gx = -n.x / n.z, gy = -n.y / n.z;
    const double rx = q.y - p.y, ry = -(q.x - p.x);  // right of p -> q
    if (gx * rx + gy * ry < 0) {
      std::swap(s.a, s.b);
      std::swap(s.ea, s.eb);
    }
    out.push_back(s);
  }
  return out;
}

// Union-find over crossed edges: one component per curve of the perturbed level (level - epsilon).
struct Dsu {
  std::vector<int> p;
  int find(int x) { return p[x] == x ? x : p[x] = find(p[x]); }
};

struct RefLevel {
  std::size_t curves = 0;  // components whose nonzero segments do not all cancel in reverse pairs
  double length = 0;       // total length of their segments, reverse pairs cancelled
};

RefLevel ref_level(const Tin& tin, double level) {
  const std::vector<RefSegment> segs = ref_segments(tin, level);
  std::map<std::pair<Index, Index>, int> id;
  for (const RefSegment& s : segs) id.emplace(s.ea, int(id.size())), id.emplace(s.eb, int(id.size()));
  Dsu d{std::vector<int>(id.size())};
  std::iota(d.p.begin(), d.p.end(), 0);
  for (const RefSegment& s : segs) d.p[d.find(id[s.ea])] = d.find(id[s.eb]);
  // Per component: multiset of directed nonzero segments; a reverse pair cancels.
  std::map<int, std::multiset<std::tuple<double, double, double, double>>> comp;
  for (const RefSegment& s : segs) {
    auto& m = comp[d.find(id[s.ea])];
    if (s.a == s.b) continue;
    auto rev = m.find({s.b.x, s.b.y, s.a.x, s.a.y});
    if (rev != m.end()) m.erase(rev);
    else m.insert({s.a.x, s.a.y, s.b.x, s.b.y});
  }
  RefLevel r;
  for (auto& [c, m] : comp) {
    if (m.empty()) continue;
    ++r.curves;
    for (auto& [ax, ay, bx, by] : m) r.length += std::hypot(bx - ax, by - ay);
  }
  return r;
}

// ---- Validity checks shared by the degenerate-data tests ---------------------------------------------

int orient(Vec3 a, Vec3 b, Vec3 c) {
  const double d = (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
  return (d > 0) - (d < 0);
}

bool properly_cross(Vec3 a, Vec3 b, Vec3 c, Vec3 d) {
  const int o1 = orient(a, b, c), o2 = orient(a, b, d), o3 = orient(c, d, a), o4 = orient(c, d, b);
  return o1 * o2 < 0 && o3 * o4 < 0;
}

// Proper crossings between any two segments of the lines: of one line, one level or different levels.
std::size_t proper_crossings(const std::vector<ContourLine>& lines) {
  std::vector<std::pair<Vec3, Vec3>> segs;
  for (const ContourLine& l : lines)
    for (std::size_t i = 1; i < l.points.size(); ++i) segs.push_back({l.points[i - 1], l.points[i]});
  std::size_t crossings = 0;
  for (std::size_t i = 0; i < segs.size(); ++i)
    for (std::size_t j = i + 1; j < segs.size(); ++j)
      if (properly_cross(segs[i].first, segs[i].second, segs[j].first, segs[j].second)) ++crossings;
  return crossings;
}

bool is_vertex_at(const Tin& tin, Vec3 p, double level) {
  return std::any_of(tin.vertices.begin(), tin.vertices.end(),
                     [&](const Vec3& v) { return v.x == p.x && v.y == p.y && v.z == level; });
}

// Both ends of the shared segment are TIN vertices exactly at the level, joined by a TIN edge.
bool on_level_edge(const Tin& tin, Vec3 a, Vec3 b, double level) {
  return is_vertex_at(tin, a, level) && is_vertex_at(tin, b, level);
}

void check_valid(const Tin& tin, const std::vector<double>& levels, const std::vector<ContourLine>& lines) {
  using Key = std::tuple<double, double, double, double>;
  for (std::size_t k = 0; k < levels.size(); ++k) {
    std::map<Key, int> directed;  // segment -> line
    std::size_t count = 0;
    double length = 0;
    for (std::size_t li = 0; li < lines.size(); ++li) {
      const ContourLine& l = lines[li];
      if (l.level_index != k) continue;
      ++count;
      length += line_length(l);
      ASSERT_EQ(l.level, levels[k]);
      ASSERT_GE(l.points.size(), l.closed ? 4u : 2u);
      if (l.closed) EXPECT_EQ(l.points.front(), l.points.back());
      else {
        EXPECT_TRUE(on_boundary(tin, l.points.front(), 1e-9));
        EXPECT_TRUE(on_boundary(tin, l.points.back(), 1e-9));
      }
      std::map<std::pair<double, double>, int> seen;
      const std::size_t n = l.points.size() - (l.closed ? 1 : 0);
      for (std::size_t i = 0; i < n; ++i) {
        const Vec3 p = l.points[i];
        EXPECT_EQ(p.z, l.level);
        // A point repeats only where the curve touches itself at a vertex on the level.
        if (seen[{p.x, p.y}]++ > 0) {
          EXPECT_TRUE(is_vertex_at(tin, p, l.level)) << p.x << " " << p.y;
        }
      }
      for (std::size_t i = 1; i < l.points.size(); ++i) {
        const Vec3 a = l.points[i - 1], b = l.points[i];
        ASSERT_FALSE(a.x == b.x && a.y == b.y) << "zero-length segment";
        EXPECT_TRUE(directed.emplace(Key{a.x, a.y, b.x, b.y}, int(li)).second) << "segment used twice";
      }
    }
    // A segment in both directions only along a ridge exactly at the level (a zero-width region above),
    // and never within one line (such spurs are removed).
    for (const auto& [key, li] : directed) {
      const auto [ax, ay, bx, by] = key;
      auto rev = directed.find(Key{bx, by, ax, ay});
      if (rev == directed.end()) continue;
      EXPECT_NE(rev->second, li) << "spur left in a line";
      EXPECT_TRUE(on_level_edge(tin, {ax, ay, levels[k]}, {bx, by, levels[k]}, levels[k]));
    }
    const RefLevel ref = ref_level(tin, levels[k]);
    EXPECT_EQ(count, ref.curves) << "level " << levels[k];
    EXPECT_NEAR(length, ref.length, 1e-9 * std::max(1.0, ref.length)) << "level " << levels[k];
  }
  // No proper crossing between any two segments, of the same line, the same level or different levels.
  EXPECT_EQ(proper_crossings(lines), 0u);
}

double hills(double x, double y) { return 4 * std::sin(x / 13) + 3 * std::cos(y / 9) + x / 30 + 0.5 * std::sin((x + y) / 5); }

// ---- Levels -----------------------------------------------------------------------------------------

TEST(ContourLevels, IntervalLevelsAreOffsetPlusKTimesInterval) {
  const std::vector<double> l = contour_levels(0.05, 1.0, every(0.1, 0));
  ASSERT_EQ(l.size(), 10u);  // 0.1 .. 1.0; 0.1 * 10 == 1.0 exactly in doubles
  for (std::size_t k = 0; k < l.size(); ++k) EXPECT_EQ(l[k], 0 + double(k + 1) * 0.1);
  const std::vector<double> m = contour_levels(-3.2, 7.9, every(2.5, 0.5));
  EXPECT_EQ(m, (std::vector<double>{-2, 0.5, 3, 5.5}));
  EXPECT_EQ(contour_levels(3, 3, every(1)), (std::vector<double>{3}));
  EXPECT_TRUE(contour_levels(3.1, 3.9, every(1)).empty());
  EXPECT_EQ(contour_level_number(5.5, every(2.5, 0.5)), 2);
  EXPECT_EQ(contour_level_number(-2, every(2.5, 0.5)), -1);
}

TEST(ContourLevels, FixedLevelsSortedDeduplicatedInRange) {
  ContourLevels spec;
  spec.fixed = {5, 1, 3, 3, 99, -4};
  EXPECT_EQ(contour_levels(0, 10, spec), (std::vector<double>{1, 3, 5}));
  EXPECT_EQ(contour_level_number(1, spec), 1);  // position among -4, 1, 3, 5, 99
}

TEST(ContourLevels, Errors) {
  EXPECT_THROW(contour_levels(0, 1, {}), Error);
  EXPECT_THROW(contour_levels(0, 1, every(-1)), Error);
  EXPECT_THROW(contour_levels(0, 1e9, every(1)), Error);  // more than 100000 levels
  EXPECT_THROW(contour(grid_tin(2, 2, 0, 0, hills), {2, 1}), Error);
}

// ---- Exact geometry -----------------------------------------------------------------------------------

TEST(Contour, PlaneGivesStraightOpenLinesAtTheAnalyticPositionHighOnTheRight) {
  const double a = 0.31, b = -0.17, c = 5;
  auto plane = [&](double x, double y) { return a * x + b * y + c; };
  const Tin tin = random_tin(3000, 7, plane);
  const auto [zmin, zmax] = height_range(tin);
  const std::vector<double> levels = contour_levels(zmin, zmax, every(1.7, 0.3));
  ASSERT_GE(levels.size(), 10u);
  const std::vector<ContourLine> lines = contour(tin, levels);
  ASSERT_EQ(lines.size(), levels.size());  // a plane over a convex domain: one segment per level
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const ContourLine& l = lines[i];
    EXPECT_EQ(l.level_index, i);
    EXPECT_FALSE(l.closed);
    for (const Vec3& p : l.points) EXPECT_NEAR(plane(p.x, p.y), l.level, 1e-9);
    EXPECT_TRUE(on_boundary(tin, l.points.front(), 1e-9));
    EXPECT_TRUE(on_boundary(tin, l.points.back(), 1e-9));
    for (std::size_t j = 1; j < l.points.size(); ++j) {
      const Vec3 p = l.points[j - 1], q = l.points[j];
      const double len = seg_length(p, q);
      ASSERT_GT(len, 0);
      const double rx = (q.y - p.y) / len, ry = -(q.x - p.x) / len, mx = (p.x + q.x) / 2, my = (p.y + q.y) / 2;
      EXPECT_GT(plane(mx + 1e-3 * rx, my + 1e-3 * ry), l.level);
      EXPECT_LT(plane(mx - 1e-3 * rx, my - 1e-3 * ry), l.level);
    }
  }
}

TEST(Contour, FourTrianglePyramidGivesClockwiseSquares) {
  Tin tin;
  tin.vertices = {{-10, -10, 0}, {10, -10, 0}, {10, 10, 0}, {-10, 10, 0}, {0, 0, 10}};
  tin.triangles = {{0, 1, 4}, {1, 2, 4}, {2, 3, 4}, {3, 0, 4}};
  build_neighbours(tin);
  const std::vector<double> levels{0, 2.5, 5, 7.5, 10};
  const std::vector<ContourLine> lines = contour(tin, levels);
  // Level 0 = zmin: nothing below it. Level 10: only the apex is at or above it, a ring of zero size.
  ASSERT_EQ(lines.size(), 3u);
  for (const ContourLine& l : lines) {
    ASSERT_TRUE(l.closed);
    ASSERT_EQ(l.points.size(), 5u);
    const double h = 10 * (1 - l.level / 10);  // the corners on the hip edges
    std::set<std::pair<double, double>> corners;
    for (std::size_t i = 0; i < 4; ++i) corners.insert({l.points[i].x, l.points[i].y});
    EXPECT_EQ(corners, (std::set<std::pair<double, double>>{{-h, -h}, {h, -h}, {h, h}, {-h, h}}));
    double area2 = 0;
    for (std::size_t i = 0; i + 1 < l.points.size(); ++i)
      area2 += l.points[i].x * l.points[i + 1].y - l.points[i + 1].x * l.points[i].y;
    EXPECT_DOUBLE_EQ(area2 / 2, -(2 * h) * (2 * h));  // clockwise: the higher inside is on the right
  }
}

TEST(Contour, GridPyramidThroughVerticesGivesExactRings) {
  // z = 10 - max(|x|, |y|) on integer points, cells split along the hips: the TIN is the pyramid, and
  // every integer level runs through vertices and along edges.
  auto f = [](double x, double y) { return 10 - std::max(std::abs(x), std::abs(y)); };
  const Tin tin = grid_tin(20, 20, -10, -10, f, [](int i, int j) { return (i < 10) == (j < 10); });
  std::vector<double> levels;
  for (int z = 0; z <= 10; ++z) levels.push_back(z);
  const std::vector<ContourLine> lines = contour(tin, levels);
  ASSERT_EQ(lines.size(), 9u);  // levels 1 .. 9; level 0 is the boundary minimum, 10 the apex
  for (const ContourLine& l : lines) {
    ASSERT_TRUE(l.closed);
    const double h = 10 - l.level;
    EXPECT_EQ(l.points.size(), static_cast<std::size_t>(8 * h + 1));  // every grid point on the square
    double area2 = 0;
    for (std::size_t i = 0; i + 1 < l.points.size(); ++i) {
      EXPECT_EQ(std::max(std::abs(l.points[i].x), std::abs(l.points[i].y)), h);
      area2 += l.points[i].x * l.points[i + 1].y - l.points[i + 1].x * l.points[i].y;
    }
    EXPECT_EQ(area2 / 2, -(2 * h) * (2 * h));
  }
  check_valid(tin, levels, lines);
}

TEST(Contour, LengthsMatchAnIndependentPerTriangleSum) {
  const Tin tin = random_tin(4000, 11, hills);
  const auto [zmin, zmax] = height_range(tin);
  const std::vector<double> levels = contour_levels(zmin, zmax, every(0.5));
  const std::vector<ContourLine> lines = contour(tin, levels);
  for (std::size_t k = 0; k < levels.size(); ++k) {
    double sum = 0, ref = 0;
    for (const ContourLine& l : lines)
      if (l.level_index == k) sum += line_length(l);
    for (const RefSegment& s : ref_segments(tin, levels[k])) ref += seg_length(s.a, s.b);
    EXPECT_NEAR(sum, ref, 1e-9 * std::max(1.0, ref));
  }
}

TEST(Contour, RandomTerrainHighSideOnTheRight) {
  const Tin tin = random_tin(2000, 3, hills);
  const auto [zmin, zmax] = height_range(tin);
  const std::vector<double> levels = contour_levels(zmin, zmax, every(1));
  const std::vector<ContourLine> lines = contour(tin, levels);
  // The segment's direction must agree with the independently oriented segment on the same crossings.
  for (std::size_t k = 0; k < levels.size(); ++k) {
    std::set<std::tuple<double, double, double, double>> ref;
    for (const RefSegment& s : ref_segments(tin, levels[k])) ref.insert({s.a.x, s.a.y, s.b.x, s.b.y});
    for (const ContourLine& l : lines)
      if (l.level_index == k) {
        for (std::size_t i = 1; i < l.points.size(); ++i)
          EXPECT_TRUE(ref.count({l.points[i - 1].x, l.points[i - 1].y, l.points[i].x, l.points[i].y}));
      }
  }
  check_valid(tin, levels, lines);
}

// How many (triangle, level) crossings: the count contour() compares with kTwoThreadItems.
std::size_t crossings(const Tin& tin, const std::vector<double>& levels) {
  std::size_t n = 0;
  for (const Triangle& t : tin.triangles) {
    const double a = tin.vertices[t[0]].z, b = tin.vertices[t[1]].z, c = tin.vertices[t[2]].z;
    const double lo = std::min({a, b, c}), hi = std::max({a, b, c});
    n += static_cast<std::size_t>(std::upper_bound(levels.begin(), levels.end(), hi) -
                                  std::upper_bound(levels.begin(), levels.end(), lo));
  }
  return n;
}

void expect_thread_independent(const Tin& tin, double interval, bool split) {
  const auto [zmin, zmax] = height_range(tin);
  const std::vector<double> levels = contour_levels(zmin, zmax, every(interval));
  ASSERT_EQ(worth_two_threads(crossings(tin, levels)), split);  // the two-thread path is (not) taken
  const std::vector<ContourLine> a = contour(tin, levels, {}, 1), b = contour(tin, levels, {}, 2);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].level, b[i].level);
    EXPECT_EQ(a[i].closed, b[i].closed);
    EXPECT_EQ(a[i].points, b[i].points);
    if (i > 0) {
      EXPECT_LE(a[i - 1].level, a[i].level);
    }
  }
}

TEST(Contour, DeterministicAndThreadIndependent) {
  expect_thread_independent(random_tin(3000, 5, hills), 0.25, false);
  // Enough crossings for two threads: the levels below and above the median segment run apart.
  expect_thread_independent(random_tin(20000, 6, hills), 0.02, true);
}

// ---- Heights on the levels --------------------------------------------------------------------------

// How many triangles are flat, and how many have exactly two corners at one height: the cases the
// rule at the level has to get right.
std::pair<std::size_t, std::size_t> degenerate_triangles(const Tin& tin) {
  std::size_t flat = 0, edge = 0;
  for (const Triangle& t : tin.triangles) {
    const double a = tin.vertices[t[0]].z, b = tin.vertices[t[1]].z, c = tin.vertices[t[2]].z;
    if (a == b && b == c) ++flat;
    else if (a == b || b == c || a == c) ++edge;
  }
  return {flat, edge};
}

// Rounded heights: many flat triangles and edges at a level, which is where contouring goes wrong.
void expect_valid_at_every_unit(const Tin& tin) {
  const auto [flat, edge] = degenerate_triangles(tin);
  EXPECT_GT(flat, 100u);
  EXPECT_GT(edge, 500u);
  const auto [zmin, zmax] = height_range(tin);
  const std::vector<double> levels = contour_levels(zmin, zmax, every(1));
  const std::vector<ContourLine> lines = contour(tin, levels);
  ASSERT_GT(lines.size(), 5u);
  check_valid(tin, levels, lines);
}

TEST(Contour, RoundedRandomTerrainIsValid) {
  expect_valid_at_every_unit(random_tin(1500, 21, [](double x, double y) { return std::round(hills(x, y)); }));
}

TEST(Contour, RoundedGridTerrainWithFlatsIsValid) {
  // Heights rounded to 2 on a grid, contoured at 1: flats, edges and vertices on every other level.
  expect_valid_at_every_unit(
      grid_tin(40, 40, 0, 0, [](double x, double y) { return 2 * std::round(hills(x * 2, y * 2) / 2); }));
}

TEST(Contour, IsolatedPeakAndRidgeAtTheLevelGiveNoCurve) {
  // A 3 x 3 grid, all 0 except the centre (and then the centre row) at 1: the level-1 region has no area.
  Tin peak = grid_tin(2, 2, 0, 0, [](double x, double y) { return x == 1 && y == 1 ? 1.0 : 0.0; });
  EXPECT_TRUE(contour(peak, {1}).empty());
  Tin ridge = grid_tin(4, 2, 0, 0, [](double x, double y) { return y == 1 && x > 0 && x < 4 ? 1.0 : 0.0; });
  EXPECT_TRUE(contour(ridge, {1}).empty());
  EXPECT_EQ(contour(ridge, {0.5}).size(), 1u);  // and at 0.5 a ring around the ridge
}

TEST(Contour, ClockwiseTinGivesTheSameCurves) {
  Tin tin = random_tin(800, 9, hills);
  const auto [zmin, zmax] = height_range(tin);
  const std::vector<double> levels = contour_levels(zmin, zmax, every(1));
  const std::vector<ContourLine> ccw = contour(tin, levels);
  for (std::size_t t = 0; t < tin.triangles.size(); ++t) {
    std::swap(tin.triangles[t][1], tin.triangles[t][2]);
    std::swap(tin.neighbours[t][1], tin.neighbours[t][2]);
  }
  const std::vector<ContourLine> cw = contour(tin, levels);
  ASSERT_EQ(cw.size(), ccw.size());
  double a = 0, b = 0;
  for (const ContourLine& l : ccw) a += line_length(l);
  for (const ContourLine& l : cw) b += line_length(l);
  EXPECT_NEAR(a, b, 1e-9 * a);
  check_valid(tin, levels, cw);
}

// ---- Simplification -----------------------------------------------------------------------------------

TEST(ContourSimplify, KeepsTopologyEndsAndRings) {
  const Tin tin = random_tin(3000, 13, hills);
  const auto [zmin, zmax] = height_range(tin);
  const std::vector<double> levels = contour_levels(zmin, zmax, every(0.5));
  const std::vector<ContourLine> lines = contour(tin, levels);
  const std::vector<ContourLine> simple = simplify_contours(lines, 1.0);
  ASSERT_EQ(simple.size(), lines.size());
  std::size_t before = 0, after = 0;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const ContourLine &l = lines[i], &s = simple[i];
    before += l.points.size();
    after += s.points.size();
    EXPECT_EQ(s.closed, l.closed);
    EXPECT_EQ(s.level, l.level);
    EXPECT_EQ(s.points.front(), l.points.front());
    EXPECT_EQ(s.points.back(), l.points.back());
    EXPECT_GE(s.points.size(), l.closed ? 4u : 2u);
    // Every original point stays within the tolerance of the simplified line.
    for (const Vec3& p : l.points) {
      double d = INFINITY;
      for (std::size_t j = 1; j < s.points.size(); ++j) d = std::min(d, dist_to_segment(p, s.points[j - 1], s.points[j]));
      EXPECT_LE(d, 1.0 + 1e-9);
    }
  }
  EXPECT_LT(after, before / 2);
  EXPECT_EQ(proper_crossings(simple), 0u);
  EXPECT_EQ(simplify_contours(lines, 0).size(), lines.size());
}

// ---- CLI -----------------------------------------------------------------------------------------------

TEST(ContourCli, WritesGeoPackageAndSummarises) {
  test::TempDir tmp;
  write_tin(test::road_tin(), tmp / "road.ply");
  const test::RunResult r = test::run_tinopt("contour '" + tmp / "road.ply" + "' -o '" + tmp / "road.gpkg" + "' -i 1", tmp);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("levels"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("lines"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("road.gpkg"), std::string::npos) << r.err;
  EXPECT_TRUE(std::filesystem::exists(tmp / "road.gpkg"));
  // The same count as the library gives.
  const Tin tin = read_tin(tmp / "road.ply");
  const auto [zmin, zmax] = height_range(tin);
  const std::size_t n = contour(tin, contour_levels(zmin, zmax, every(1))).size();
  EXPECT_NE(r.err.find(" " + std::to_string(n) + " lines"), std::string::npos) << r.err;
  // Quiet: nothing on stderr; existing output refused before any work; --overwrite replaces it.
  const test::RunResult again = test::run_tinopt("contour '" + tmp / "road.ply" + "' -o '" + tmp / "road.gpkg" + "' -i 1", tmp);
  EXPECT_EQ(again.status, 1);
  EXPECT_NE(again.err.find("--overwrite"), std::string::npos) << again.err;
  const test::RunResult q =
      test::run_tinopt("contour '" + tmp / "road.ply" + "' -o '" + tmp / "road.gpkg" + "' -i 2 --overwrite -q", tmp);
  EXPECT_EQ(q.status, 0) << q.err;
  EXPECT_EQ(q.err, "");
}

TEST(ContourCli, Errors) {
  test::TempDir tmp;
  write_tin(test::road_tin(), tmp / "road.ply");
  const std::string in = "contour '" + tmp / "road.ply" + "' -o '" + tmp / "x.shp" + "'";
  const test::RunResult none = test::run_tinopt(in, tmp);
  EXPECT_EQ(none.status, 1);
  EXPECT_NE(none.err.find("-i"), std::string::npos) << none.err;
  const test::RunResult zero = test::run_tinopt(in + " -i 0", tmp);
  EXPECT_EQ(zero.status, 1);
  EXPECT_NE(zero.err.find("positive"), std::string::npos) << zero.err;
  const test::RunResult neg = test::run_tinopt(in + " -i -2", tmp);
  EXPECT_EQ(neg.status, 1);
  const test::RunResult bad = test::run_tinopt(in + " --levels 1,x", tmp);
  EXPECT_EQ(bad.status, 1);
  EXPECT_NE(bad.err.find("'x'"), std::string::npos) << bad.err;
  const test::RunResult ext = test::run_tinopt("contour '" + tmp / "road.ply" + "' -o '" + tmp / "x.abc" + "' -i 1", tmp);
  EXPECT_EQ(ext.status, 1);
  EXPECT_NE(ext.err.find("x.abc"), std::string::npos) << ext.err;
  const test::RunResult crs = test::run_tinopt(in + " -i 1 --crs EPSG:999999999", tmp);
  EXPECT_EQ(crs.status, 1);
  EXPECT_FALSE(std::filesystem::exists(tmp / "x.shp"));
  const test::RunResult ok = test::run_tinopt(in + " --levels 100,101.5 --3d --index-every 2 --simplify 0.2 -q", tmp);
  EXPECT_EQ(ok.status, 0) << ok.err;
  EXPECT_TRUE(std::filesystem::exists(tmp / "x.shp"));
}

}  // namespace
}  // namespace tinopt
