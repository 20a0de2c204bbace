// Contours of tiled runs: contour_pieces() of the parts of a TIN, joined by join_pieces(), give contour() of
// the whole TIN bit for bit; the ends of open curves; overlap errors; the tile file format.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <functional>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <tuple>

#include "contour/contour.h"
#include "contour/contour_pieces.h"
#include "core/error.h"
#include "core/rng.h"
#include "core/tin.h"
#include "test_util.h"
#include "triangulate/delaunay.h"

namespace tinopt {
namespace {

using HeightFn = std::function<double(double, double)>;

Tin random_tin(std::size_t n, std::uint64_t seed, const HeightFn& f) {
  std::vector<Vec3> p = test::random_points(n, seed);
  for (Vec3& q : p) q.z = f(q.x, q.y);
  return triangulate(p).tin;
}

// A regular grid of unit cells, triangulated by triangulate() (co-circular cells: CGAL picks the diagonals),
// with integer heights: with integer levels many vertices, edges and whole triangles lie on a level.
Tin integer_grid_tin(int nx, int ny) {
  std::vector<Vec3> p;
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i)
      p.push_back({double(i), double(j), std::round(3 * std::sin(i / 2.5) + 2 * std::cos(j / 3.0) + 0.5 * std::sin((i + j) / 1.7))});
  return triangulate(p).tin;
}

double sines(double x, double y) { return 10 + 3 * std::sin(x / 9) * std::cos(y / 11) + 1.5 * std::sin((x + 2 * y) / 5); }

// A hill in the middle: every curve above the boundary's height is closed.
double hill(double x, double y) { return 20 * std::exp(-((x - 50) * (x - 50) + (y - 50) * (y - 50)) / 600) + std::sin(x / 4); }

std::vector<double> levels_of(const Tin& tin, double interval) {
  const auto [lo, hi] = height_range(tin);
  ContourLevels s;
  s.interval = interval;
  return contour_levels(lo, hi, s);
}

struct Part {
  Tin tin;
  std::vector<std::uint64_t> ids;
};

// The parts of `tin` given by owner[t], each its own Tin with its vertices renumbered.
std::vector<Part> cut(const Tin& tin, const std::vector<int>& owner, int parts) {
  std::vector<Part> out(static_cast<std::size_t>(parts));
  std::vector<std::vector<Index>> local(out.size(), std::vector<Index>(tin.vertices.size(), kNone));
  for (std::size_t t = 0; t < tin.triangles.size(); ++t) {
    const auto k = static_cast<std::size_t>(owner[t]);
    Triangle tri;
    for (int i = 0; i < 3; ++i) {
      const Index v = tin.triangles[t][i];
      Index& l = local[k][static_cast<std::size_t>(v)];
      if (l == kNone) {
        l = static_cast<Index>(out[k].tin.vertices.size());
        out[k].tin.vertices.push_back(tin.vertices[static_cast<std::size_t>(v)]);
        out[k].ids.push_back(static_cast<std::uint64_t>(v));
      }
      tri[i] = l;
    }
    out[k].tin.triangles.push_back(tri);
  }
  for (Part& p : out) build_neighbours(p.tin);
  return out;
}

// Owners by centroid in a gx x gy grid of rectangles over the TIN's extent.
std::vector<int> by_rectangles(const Tin& tin, int gx, int gy) {
  double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
  for (const Vec3& v : tin.vertices) x0 = std::min(x0, v.x), y0 = std::min(y0, v.y), x1 = std::max(x1, v.x), y1 = std::max(y1, v.y);
  std::vector<int> owner;
  for (const Triangle& t : tin.triangles) {
    const double cx = (tin.vertices[t[0]].x + tin.vertices[t[1]].x + tin.vertices[t[2]].x) / 3;
    const double cy = (tin.vertices[t[0]].y + tin.vertices[t[1]].y + tin.vertices[t[2]].y) / 3;
    const int i = std::clamp(static_cast<int>((cx - x0) / (x1 - x0) * gx), 0, gx - 1);
    const int j = std::clamp(static_cast<int>((cy - y0) / (y1 - y0) * gy), 0, gy - 1);
    owner.push_back(j * gx + i);
  }
  return owner;
}

std::vector<int> at_random(const Tin& tin, int parts, std::uint64_t seed) {
  Rng rng(seed);
  std::vector<int> owner(tin.triangles.size());
  for (int& o : owner) o = static_cast<int>(rng.below(static_cast<std::uint32_t>(parts)));
  return owner;
}

std::vector<ContourPiece> all_pieces(const std::vector<Part>& parts, const std::vector<double>& levels) {
  std::vector<ContourPiece> all;
  for (const Part& p : parts) {
    std::vector<ContourPiece> q = contour_pieces(p.tin, levels, p.ids);
    all.insert(all.end(), q.begin(), q.end());
  }
  return all;
}

// ---- Comparing lines bit for bit ----

using Bits = std::array<std::uint64_t, 3>;
Bits bits(const Vec3& p) {
  return {std::bit_cast<std::uint64_t>(p.x), std::bit_cast<std::uint64_t>(p.y), std::bit_cast<std::uint64_t>(p.z)};
}

// A line as (level index, closed, points as bits); a ring written from its smallest rotation (by value, so
// that it is independent of join_pieces' own choice), without its closing point.
using Canon = std::tuple<std::size_t, bool, std::vector<Bits>>;
Canon canon(const ContourLine& l) {
  std::vector<Vec3> p = l.points;
  if (l.closed) {
    p.pop_back();
    std::vector<Vec3> best = p;
    auto less = [](const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
      return std::lexicographical_compare(a.begin(), a.end(), b.begin(), b.end(), [](const Vec3& u, const Vec3& v) {
        return std::tie(u.x, u.y, u.z) < std::tie(v.x, v.y, v.z);
      });
    };
    for (std::size_t i = 1; i < p.size(); ++i) {
      std::vector<Vec3> r(p.begin() + static_cast<std::ptrdiff_t>(i), p.end());
      r.insert(r.end(), p.begin(), p.begin() + static_cast<std::ptrdiff_t>(i));
      if (less(r, best)) best = r;
    }
    p = best;
  }
  std::vector<Bits> b;
  for (const Vec3& q : p) b.push_back(bits(q));
  return {l.level_index, l.closed, b};
}

std::multiset<Canon> canon_set(const std::vector<ContourLine>& lines) {
  std::multiset<Canon> s;
  for (const ContourLine& l : lines) s.insert(canon(l));
  return s;
}

double total_length(const std::vector<ContourLine>& lines) {
  double s = 0;
  for (const ContourLine& l : lines)
    for (std::size_t i = 1; i < l.points.size(); ++i)
      s += std::hypot(l.points[i].x - l.points[i - 1].x, l.points[i].y - l.points[i - 1].y);
  return s;
}

// Boundary edges of the whole TIN as sorted vertex pairs.
std::set<std::array<std::uint64_t, 2>> boundary_edges(const Tin& tin) {
  std::set<std::array<std::uint64_t, 2>> out;
  for (std::size_t t = 0; t < tin.triangles.size(); ++t)
    for (int i = 0; i < 3; ++i)
      if (tin.neighbours[t][i] == kNone) {
        const auto a = static_cast<std::uint64_t>(tin.triangles[t][next3(i)]);
        const auto b = static_cast<std::uint64_t>(tin.triangles[t][prev3(i)]);
        out.insert({std::min(a, b), std::max(a, b)});
      }
  return out;
}

// Cuts, contours the parts, joins and compares with contour() of the whole; returns the pieces.
std::vector<ContourPiece> expect_joins_to_whole(const Tin& tin, const std::vector<double>& levels,
                                                const std::vector<int>& owner, int parts, const std::string& what) {
  SCOPED_TRACE(what);
  const std::vector<ContourLine> whole = contour(tin, levels);
  const std::vector<ContourPiece> pieces = all_pieces(cut(tin, owner, parts), levels);
  JoinReport rep;
  const std::vector<ContourLine> joined = join_pieces(pieces, &rep);
  EXPECT_EQ(rep.pieces, pieces.size());
  EXPECT_EQ(joined.size(), whole.size());
  std::size_t closed_whole = 0, closed_joined = 0;
  for (const ContourLine& l : whole) closed_whole += l.closed;
  for (const ContourLine& l : joined) closed_joined += l.closed;
  EXPECT_EQ(closed_joined, closed_whole);
  const double lw = total_length(whole), lj = total_length(joined);
  EXPECT_NEAR(lj, lw, 1e-12 * lw);
  EXPECT_TRUE(canon_set(joined) == canon_set(whole));
  for (const ContourLine& l : joined) {
    EXPECT_EQ(l.from_edge[0], kNone);
    if (l.closed) {
      EXPECT_GE(l.points.size(), 4u);
      EXPECT_TRUE(bits(l.points.front()) == bits(l.points.back()));
    } else {
      EXPECT_GE(l.points.size(), 2u);
    }
  }
  // The loose ends, counted independently: all on the whole TIN's boundary.
  const auto boundary = boundary_edges(tin);
  std::set<std::pair<std::size_t, std::array<std::uint64_t, 2>>> starts, ends;
  for (const ContourPiece& p : pieces)
    if (!p.closed) {
      starts.insert({p.level_index, p.from});
      ends.insert({p.level_index, p.to});
    }
  std::size_t loose = 0;
  for (const auto& s : starts)
    if (!ends.count(s)) {
      ++loose;
      EXPECT_TRUE(boundary.count(s.second)) << "loose start off the boundary";
    }
  for (const auto& e : ends)
    if (!starts.count(e)) {
      ++loose;
      EXPECT_TRUE(boundary.count(e.second)) << "loose end off the boundary";
    }
  EXPECT_EQ(rep.loose_ends, loose);
  // The report lists each of them, with the crossing where its line stops.
  EXPECT_EQ(rep.loose.size(), loose);
  for (const LooseEnd& l : rep.loose) {
    EXPECT_TRUE(boundary.count(l.edge)) << "listed loose end off the boundary";
    EXPECT_TRUE(starts.count({l.level_index, l.edge}) != ends.count({l.level_index, l.edge}));
  }
  std::size_t matched = 0;
  for (const auto& e : ends) matched += starts.count(e);
  EXPECT_EQ(rep.joins, matched);
  return pieces;
}

struct Case {
  std::string name;
  Tin tin;
  std::vector<double> levels;
};

std::vector<Case> cases() {
  std::vector<Case> c;
  c.push_back({"sines", random_tin(3000, 11, sines), {}});
  c.back().levels = levels_of(c.back().tin, 0.5);
  c.push_back({"hill", random_tin(2000, 12, hill), {}});
  c.back().levels = levels_of(c.back().tin, 1.0);
  c.push_back({"integer grid", integer_grid_tin(40, 30), {}});
  c.back().levels = levels_of(c.back().tin, 1.0);
  return c;
}

TEST(ContourPieces, JoinedPartsEqualTheWholeTin) {
  for (const Case& c : cases()) {
    ASSERT_FALSE(contour(c.tin, c.levels).empty()) << c.name;
    for (auto [gx, gy] : {std::pair{2, 1}, std::pair{2, 2}, std::pair{3, 3}}) {
      const std::string what = c.name + ", " + std::to_string(gx) + " x " + std::to_string(gy) + " rectangles";
      const auto pieces = expect_joins_to_whole(c.tin, c.levels, by_rectangles(c.tin, gx, gy), gx * gy, what);
      EXPECT_GT(pieces.size(), contour(c.tin, c.levels).size()) << what << ": the seams cut no curve";
    }
    for (int parts : {2, 4, 9}) {
      const std::string what = c.name + ", " + std::to_string(parts) + " random parts";
      const auto pieces = expect_joins_to_whole(c.tin, c.levels, at_random(c.tin, parts, 100 + parts), parts, what);
      // On the integer grid, many pieces are a lone vertex on the level between two seam edges.
      if (c.name == "integer grid") {
        EXPECT_GT(std::count_if(pieces.begin(), pieces.end(), [](const ContourPiece& p) { return p.points.size() == 1; }), 100)
            << what;
      }
    }
  }
}

TEST(ContourPieces, ClosedCurvesLeaveNoLooseEnds) {
  const Tin tin = random_tin(2000, 12, hill);
  const auto [lo, hi] = height_range(tin);
  (void)lo;
  double edge_max = -1e300;
  for (const auto& e : boundary_edges(tin)) edge_max = std::max({edge_max, tin.vertices[e[0]].z, tin.vertices[e[1]].z});
  std::vector<double> levels;
  for (double z = std::floor(edge_max) + 1; z < hi; z += 1) levels.push_back(z);
  ASSERT_GT(levels.size(), 5u);
  for (int parts : {2, 4, 9}) {
    JoinReport rep;
    const auto lines = join_pieces(all_pieces(cut(tin, at_random(tin, parts, 7), parts), levels), &rep);
    EXPECT_EQ(rep.loose_ends, 0u);
    EXPECT_GT(rep.joins, 0u);
    ASSERT_FALSE(lines.empty());
    for (const ContourLine& l : lines) EXPECT_TRUE(l.closed);
    EXPECT_TRUE(canon_set(lines) == canon_set(contour(tin, levels)));
  }
}

TEST(ContourPieces, OutputDoesNotDependOnThePiecesOrder) {
  for (const Case& c : cases()) {
    std::vector<ContourPiece> pieces = all_pieces(cut(c.tin, at_random(c.tin, 9, 5), 9), c.levels);
    const std::vector<ContourLine> ref = join_pieces(pieces);
    Rng rng(99);
    for (int round = 0; round < 3; ++round) {
      for (std::size_t i = pieces.size(); i > 1; --i)
        std::swap(pieces[i - 1], pieces[rng.below(static_cast<std::uint32_t>(i))]);
      const std::vector<ContourLine> again = join_pieces(pieces);
      ASSERT_EQ(again.size(), ref.size()) << c.name;
      for (std::size_t i = 0; i < ref.size(); ++i) {
        EXPECT_EQ(again[i].level_index, ref[i].level_index) << c.name;
        EXPECT_EQ(again[i].closed, ref[i].closed) << c.name;
        ASSERT_EQ(again[i].points.size(), ref[i].points.size()) << c.name << " line " << i;
        for (std::size_t j = 0; j < ref[i].points.size(); ++j)
          ASSERT_TRUE(bits(again[i].points[j]) == bits(ref[i].points[j])) << c.name << " line " << i << " point " << j;
      }
    }
  }
}

TEST(ContourPieces, OpenCurvesEndOnBoundaryEdgesThroughTheirEndPoints) {
  for (const Case& c : cases()) {
    const auto boundary = boundary_edges(c.tin);
    std::size_t open = 0;
    for (const ContourLine& l : contour(c.tin, c.levels)) {
      if (l.closed) {
        EXPECT_EQ(l.from_edge, (std::array<Index, 2>{kNone, kNone}));
        EXPECT_EQ(l.to_edge, (std::array<Index, 2>{kNone, kNone}));
        continue;
      }
      ++open;
      for (auto [e, p] : {std::pair{l.from_edge, l.points.front()}, std::pair{l.to_edge, l.points.back()}}) {
        ASSERT_LT(e[0], e[1]) << c.name;
        EXPECT_TRUE(boundary.count({static_cast<std::uint64_t>(e[0]), static_cast<std::uint64_t>(e[1])})) << c.name;
        // The crossing of that edge (contour.h: from the endpoints sorted by z), bit for bit, on the edge.
        Vec3 a = c.tin.vertices[e[0]], b = c.tin.vertices[e[1]];
        if (a.z >= l.level) std::swap(a, b);
        ASSERT_LT(a.z, l.level) << c.name;
        ASSERT_GE(b.z, l.level) << c.name;
        const double f = (l.level - a.z) / (b.z - a.z);
        const Vec3 q = b.z == l.level ? b : Vec3{a.x + f * (b.x - a.x), a.y + f * (b.y - a.y), l.level};
        EXPECT_TRUE(bits(p) == bits(q)) << c.name;
        const double cr = (b.x - a.x) * (p.y - a.y) - (b.y - a.y) * (p.x - a.x);
        EXPECT_LE(std::abs(cr), 1e-9 * ((b.x - a.x) * (b.x - a.x) + (b.y - a.y) * (b.y - a.y))) << c.name;
        EXPECT_GE(std::min(a.x, b.x) <= p.x && p.x <= std::max(a.x, b.x), true) << c.name;
      }
    }
    EXPECT_GT(open, 0u) << c.name;
  }
}

TEST(ContourPieces, OverlappingPartsAreAnErrorNamingTheEdge) {
  const Case c = cases()[0];
  const std::vector<Part> parts = cut(c.tin, by_rectangles(c.tin, 2, 2), 4);
  std::vector<ContourPiece> pieces = all_pieces(parts, c.levels);
  const std::vector<ContourPiece> again = contour_pieces(parts[0].tin, c.levels, parts[0].ids);
  pieces.insert(pieces.end(), again.begin(), again.end());
  const std::string e = test::error_of([&] { join_pieces(pieces); });
  EXPECT_NE(e.find("two pieces of level"), std::string::npos) << e;
  EXPECT_NE(e.find("start on edge {"), std::string::npos) << e;
  // The edge named is one the repeated part's pieces start on.
  bool named = false;
  for (const ContourPiece& p : again)
    if (!p.closed && e.find("edge {" + std::to_string(p.from[0]) + ", " + std::to_string(p.from[1]) + "}") != std::string::npos)
      named = true;
  EXPECT_TRUE(named) << e;
}

TEST(ContourPieces, JoinedEndsMustAgreeOnTheCrossing) {
  const Case c = cases()[0];
  std::vector<ContourPiece> pieces = all_pieces(cut(c.tin, by_rectangles(c.tin, 2, 1), 2), c.levels);
  for (ContourPiece& p : pieces)
    if (!p.closed) {
      p.points.back().x = std::nextafter(p.points.back().x, 1e300);
      break;
    }
  const std::string e = test::error_of([&] { join_pieces(pieces); });
  EXPECT_NE(e.find("disagree on the crossing of edge {"), std::string::npos) << e;
}

TEST(ContourPieces, VertexIdsMustMatchTheVertices) {
  const Case c = cases()[0];
  EXPECT_NE(test::error_of([&] { contour_pieces(c.tin, c.levels, {1, 2, 3}); }).find("3 global vertex ids for"),
            std::string::npos);
}

// ---- The tile file ----

std::string written(const std::vector<ContourPiece>& pieces) {
  std::ostringstream out;
  write_pieces(out, pieces);
  return out.str();
}

std::string read_error(const std::string& bytes) {
  return test::error_of([&] {
    std::istringstream in(bytes);
    read_pieces(in, "tile-7.pieces");
  });
}

void put_u64_at(std::string& b, std::size_t at, std::uint64_t v) {
  for (int i = 0; i < 8; ++i) b[at + static_cast<std::size_t>(i)] = static_cast<char>((v >> (8 * i)) & 0xff);
}

TEST(ContourPieces, FileRoundTripIsBitExact) {
  const Case c = cases()[2];
  std::vector<ContourPiece> pieces = all_pieces(cut(c.tin, at_random(c.tin, 4, 3), 4), c.levels);
  ContourPiece odd;  // awkward doubles survive too
  odd.level_index = std::uint64_t{1} << 40;
  odd.level = -0.0;
  odd.from = {0, ~std::uint64_t{0}};
  odd.to = {std::uint64_t{1} << 63, 5};
  odd.points = {{std::numeric_limits<double>::denorm_min(), -0.0, std::nan("0x5")},
                {std::numeric_limits<double>::infinity(), -1e308, 0.1}};
  pieces.push_back(odd);
  const std::string b = written(pieces);
  std::istringstream in(b);
  const std::vector<ContourPiece> back = read_pieces(in, "x");
  ASSERT_EQ(back.size(), pieces.size());
  for (std::size_t i = 0; i < pieces.size(); ++i) {
    EXPECT_EQ(back[i].level_index, pieces[i].level_index);
    EXPECT_EQ(std::bit_cast<std::uint64_t>(back[i].level), std::bit_cast<std::uint64_t>(pieces[i].level));
    EXPECT_EQ(back[i].closed, pieces[i].closed);
    EXPECT_EQ(back[i].from, pieces[i].from);
    EXPECT_EQ(back[i].to, pieces[i].to);
    ASSERT_EQ(back[i].points.size(), pieces[i].points.size());
    for (std::size_t j = 0; j < pieces[i].points.size(); ++j) EXPECT_TRUE(bits(back[i].points[j]) == bits(pieces[i].points[j]));
  }
  EXPECT_EQ(written(back), b);
  // Empty too.
  std::istringstream none(written({}));
  EXPECT_TRUE(read_pieces(none, "none").empty());
}

TEST(ContourPieces, BadFilesNameTheSourceAndTheOffset) {
  ContourPiece p;
  p.level_index = 3;
  p.level = 2.5;
  p.from = {1, 2};
  p.to = {3, 4};
  p.points = {{0, 0, 2.5}, {1, 0, 2.5}, {1, 1, 2.5}};
  const std::string b = written({p, p});
  // Layout: magic 0, version 8, count 12; piece at 20: level index 20, level 28, closed 36, edges 37..68,
  // point count 69, points 77..148; second piece at 149.
  ASSERT_EQ(b.size(), 20u + 2 * 129u);
  // Cut anywhere: truncated, at the cut.
  for (std::size_t n : {0, 5, 8, 11, 12, 19, 20, 36, 37, 70, 100, 148, 149, 200, 277}) {
    const std::string e = read_error(b.substr(0, n));
    EXPECT_NE(e.find("tile-7.pieces: truncated contour pieces file"), std::string::npos) << n << ": " << e;
    EXPECT_NE(e.find("at byte " + std::to_string(n)), std::string::npos) << n << ": " << e;
  }
  std::string m = b;
  m[2] = 'X';
  EXPECT_EQ(read_error(m), "tile-7.pieces: not a contour pieces file (no TINOPTCP magic) at byte 0");
  m = b;
  m[8] = 2;
  EXPECT_NE(read_error(m).find("version 2 (this build reads 1) at byte 8"), std::string::npos) << read_error(m);
  m = b;
  put_u64_at(m, 12, std::uint64_t{1} << 50);  // far more pieces than the limit
  EXPECT_NE(read_error(m).find("more than the limit 4294967296 at byte 12"), std::string::npos) << read_error(m);
  m = b;
  put_u64_at(m, 12, kMaxPieces);  // within the limit, a lie: no allocation for it, truncated after the data
  EXPECT_NE(read_error(m).find("truncated contour pieces file: level index cut off at byte 278"), std::string::npos)
      << read_error(m);
  m = b;
  put_u64_at(m, 69, kMaxPiecePoints);  // a lying point count within the limit
  EXPECT_NE(read_error(m).find("truncated contour pieces file: point cut off at byte 278"), std::string::npos) << read_error(m);
  m = b;
  put_u64_at(m, 69, ~std::uint64_t{0});
  EXPECT_NE(read_error(m).find("points in piece 0 (1 to 4294967296) at byte 69"), std::string::npos) << read_error(m);
  m = b;
  put_u64_at(m, 149 + 49, 0);
  EXPECT_NE(read_error(m).find("0 points in piece 1 (1 to 4294967296) at byte 198"), std::string::npos) << read_error(m);
  m = b;
  m[36] = 7;
  EXPECT_NE(read_error(m).find("closed flag 7 of piece 0 (must be 0 or 1) at byte 36"), std::string::npos) << read_error(m);
  EXPECT_NE(read_error(b + "z").find("bytes after the last of 2 contour pieces at byte 278"), std::string::npos)
      << read_error(b + "z");
}

}  // namespace
}  // namespace tinopt
