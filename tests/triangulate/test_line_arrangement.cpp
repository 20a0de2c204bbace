// The lines' arrangement (triangulate/line_arrangement.h): what every tile of a tiled run names alike.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <set>

#include "core/predicates.h"
#include "core/rng.h"
#include "triangulate/delaunay.h"
#include "triangulate/line_arrangement.h"

namespace tinopt {
namespace {

constexpr double kX0 = 612345.5, kY0 = 4401234.25;

// Random 3D polylines over 100 m that cross each other, one 2D, one meeting another's point, and a ring.
Constraints tangle(std::uint64_t seed) {
  Rng rng(seed);
  Constraints c;
  for (int k = 0; k < 12; ++k) {
    ConstraintLine l;
    for (int i = 0; i < 4; ++i) l.points.push_back({kX0 + rng.uniform(5, 95), kY0 + rng.uniform(5, 95), 100 + rng.uniform(0, 5)});
    l.has_z = k != 3;
    l.where = "line " + std::to_string(k);
    c.breaklines.push_back(l);
  }
  c.breaklines[5].points.push_back(c.breaklines[2].points[1]);  // a point shared with another line
  c.boundary.push_back({{{kX0 + 2, kY0 + 2, 0}, {kX0 + 98, kY0 + 2, 0}, {kX0 + 98, kY0 + 98, 0}, {kX0 + 2, kY0 + 98, 0}}, false, "ring"});
  for (auto* set : {&c.breaklines, &c.boundary})
    for (ConstraintLine& l : *set)
      if (!l.has_z)
        for (Vec3& p : l.points) p.z = 100;  // "draped"
  c.draped = true;
  return c;
}

TEST(LineArrangement, PiecesMeetOnlyAtVerticesAndEveryVertexHasOneNumber) {
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    const Constraints c = tangle(seed);
    const LineArrangement a = arrange_lines(c, seed % 2 ? 7.5 : 0);
    ASSERT_EQ(a.lines, 13u);
    ASSERT_EQ(a.breaklines, 12u);
    std::size_t points = 0, crossings = 0, splits = 0;
    for (const auto* set : {&c.breaklines, &c.boundary})
      for (const ConstraintLine& l : *set) points += l.points.size();
    ASSERT_EQ(a.line_vertex.size(), points);
    // A line point's vertex is at its XY; the shared point made no vertex of its own.
    std::size_t r = 0;
    for (const auto* set : {&c.breaklines, &c.boundary})
      for (const ConstraintLine& l : *set)
        for (const Vec3& p : l.points) {
          const Vec3& v = a.vertices[a.line_vertex[r]];
          EXPECT_TRUE(v.x == p.x && v.y == p.y) << "seed " << seed << " point " << r;
          if (a.line_first[r]) {
            EXPECT_EQ(a.number[a.line_vertex[r]], static_cast<std::int64_t>(r));
          }
          ++r;
        }
    EXPECT_EQ(std::count(a.line_first.begin(), a.line_first.end(), 0), 1);
    EXPECT_EQ(std::set<std::int64_t>(a.number.begin(), a.number.end()).size(), a.vertices.size());
    for (std::uint8_t k : a.kind) crossings += k == LineArrangement::kCrossing, splits += k == LineArrangement::kSplit;
    EXPECT_GT(crossings, 10u) << "seed " << seed;
    EXPECT_EQ(splits > 0, seed % 2 == 1);
    // No two pieces cross or overlap, and each crossing ends four pieces (a line may cross itself).
    std::map<Index, int> ends_at;
    for (std::size_t i = 0; i < a.pieces.size(); ++i) {
      const auto& p = a.pieces[i];
      ++ends_at[p.a], ++ends_at[p.b];
      EXPECT_EQ(p.ring, p.line == 12u);
      for (std::size_t j = i + 1; j < a.pieces.size(); ++j) {
        const auto& q = a.pieces[j];
        const Vec3 &p0 = a.vertices[p.a], &p1 = a.vertices[p.b], &q0 = a.vertices[q.a], &q1 = a.vertices[q.b];
        const int o1 = orient2d(p0, p1, q0), o2 = orient2d(p0, p1, q1), o3 = orient2d(q0, q1, p0), o4 = orient2d(q0, q1, p1);
        const bool shared = p.a == q.a || p.a == q.b || p.b == q.a || p.b == q.b;
        bool cross = o1 * o2 <= 0 && o3 * o4 <= 0;
        if (o1 == 0 && o2 == 0) {  // collinear: apart unless their spans overlap
          const bool by_x = p0.x != p1.x;
          auto lo = [&](const Vec3& u, const Vec3& v) { return by_x ? std::min(u.x, v.x) : std::min(u.y, v.y); };
          auto hi = [&](const Vec3& u, const Vec3& v) { return by_x ? std::max(u.x, v.x) : std::max(u.y, v.y); };
          cross = std::max(lo(p0, p1), lo(q0, q1)) < std::min(hi(p0, p1), hi(q0, q1)) ||
                  (!shared && std::max(lo(p0, p1), lo(q0, q1)) == std::min(hi(p0, p1), hi(q0, q1)));
          if (p.a == q.a && p.b == q.b) cross = false;  // one piece of two lines
        } else if (shared) {
          cross = false;
        }
        EXPECT_FALSE(cross) << "seed " << seed << ": pieces " << i << " and " << j;
      }
    }
    for (std::size_t v = 0; v < a.vertices.size(); ++v)
      if (a.kind[v] == LineArrangement::kCrossing) {
        EXPECT_EQ(ends_at[static_cast<Index>(v)], 4) << "seed " << seed;
      }
    // Its TIN is the one triangulate() builds from the lines themselves, vertex for vertex and number for number.
    std::vector<Vec3> pts;
    Rng rng(seed + 100);
    for (int k = 0; k < 600; ++k) pts.push_back({kX0 + rng.uniform(0, 100), kY0 + rng.uniform(0, 100), 100});
    for (double u : {0.0, 100.0})
      for (double w : {0.0, 100.0}) pts.push_back({kX0 + u, kY0 + w, 100});
    TriangulateOptions o;
    o.max_edge = seed % 2 ? 7.5 : 0;
    o.trim_long = false;
    const TriangulateResult x = triangulate(pts, c, o), y = triangulate(pts, a, o);
    EXPECT_EQ(x.tin.triangles, y.tin.triangles);
    EXPECT_TRUE(x.tin.vertices == y.tin.vertices);
    EXPECT_EQ(x.constraint_vertex_number, y.constraint_vertex_number);
    EXPECT_EQ(x.intersection_vertices, crossings);  // no crossing falls on a point
  }
}

// The numbers do not depend on which points are triangulated, nor on which pieces a TIN inserts.
// The part of `a` that a tile inserts, built as LineIndex::choose builds it: the pieces where `take` says so
// (and the vertices they use), in the whole arrangement's order, the pieces' ends renumbered.
LineArrangement part_of(const LineArrangement& a, const std::vector<char>& take) {
  std::vector<Index> local(a.vertices.size(), kNone);
  for (std::size_t k = 0; k < a.pieces.size(); ++k)
    if (take[k]) local[a.pieces[k].a] = local[a.pieces[k].b] = 0;
  LineArrangement part;
  part.breaklines = a.breaklines;
  part.lines = a.lines;
  for (std::size_t v = 0; v < a.vertices.size(); ++v) {
    if (local[v] == kNone) continue;
    local[v] = static_cast<Index>(part.vertices.size());
    part.vertices.push_back(a.vertices[v]);
    part.number.push_back(a.number[v]);
    part.kind.push_back(a.kind[v]);
    part.sets_z.push_back(a.sets_z[v]);
    part.z_spread.push_back(a.z_spread[v]);
    part.points_at.push_back(a.points_at[v]);
    part.made.push_back(a.made[v]);
  }
  for (std::size_t k = 0; k < a.pieces.size(); ++k)
    if (take[k]) {
      LineArrangement::Piece p = a.pieces[k];
      p.a = local[p.a], p.b = local[p.b];
      part.pieces.push_back(p);
    }
  return part;
}

TEST(LineArrangement, AChosenPartNamesItsVerticesAsTheWholeDoes) {
  const Constraints c = tangle(7);
  const LineArrangement a = arrange_lines(c, 0);
  std::vector<char> take(a.pieces.size(), 0);
  for (std::size_t k = 0; k < a.pieces.size(); ++k) take[k] = a.pieces[k].ring || a.vertices[a.pieces[k].a].x < kX0 + 50;
  const LineArrangement half = part_of(a, take);
  ASSERT_LT(half.pieces.size(), a.pieces.size());
  ASSERT_LT(half.vertices.size(), a.vertices.size());
  Rng rng(5);
  std::vector<Vec3> pts;
  for (int k = 0; k < 900; ++k) pts.push_back({kX0 + rng.uniform(0, 100), kY0 + rng.uniform(0, 100), 100});
  const TriangulateResult whole = triangulate(pts, a), part = triangulate(pts, half);
  std::map<std::int64_t, Vec3> named;
  for (std::size_t v = 0; v < whole.tin.vertices.size(); ++v)
    if (whole.constraint_vertex_number[v] >= 0) named[whole.constraint_vertex_number[v]] = whole.tin.vertices[v];
  std::size_t seen = 0;
  for (std::size_t v = 0; v < part.tin.vertices.size(); ++v) {
    if (part.constraint_vertex_number[v] < 0) continue;
    ++seen;
    const Vec3& w = named.at(part.constraint_vertex_number[v]);
    EXPECT_TRUE(w.x == part.tin.vertices[v].x && w.y == part.tin.vertices[v].y && w.z == part.tin.vertices[v].z);
  }
  EXPECT_GT(seen, 10u);
  EXPECT_LT(part.constrained_edges.size(), whole.constrained_edges.size());
  EXPECT_LT(part.intersection_vertices, whole.intersection_vertices);
}

}  // namespace
}  // namespace tinopt
