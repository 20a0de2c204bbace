#include "terrains.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <functional>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <unordered_map>

namespace tinopt::terrains {



// ---------------------------------------------------------------------------------------------------
// Common helpers

bool contains(const Extent& e, double x, double y) { return x >= e.x0 && x <= e.x1 && y >= e.y0 && y <= e.y1; }

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

void require(bool ok, const char* what) {
  if (!ok) throw std::invalid_argument(std::string("tinopt::terrains: ") + what);
}

void check_sampling(const SampleParams& s) {
  require(s.crease_spacing > 0, "crease_spacing must be > 0");
  require(s.boundary_spacing > 0, "boundary_spacing must be > 0");
  require(s.min_separation > 0, "min_separation must be > 0");
}

Extent make_extent(double ox, double oy, double sx, double sy) {
  require(sx > 0 && sy > 0, "extent sizes must be > 0");
  return {ox, oy, ox + sx, oy + sy};
}

// Accepts points in priority order, refusing any closer than `sep` in XY to one already taken.
class Sampler {
 public:
  Sampler(const Extent& e, double sep) : e_(e), sep_(sep) {}

  bool add(const Vec3& q) {
    if (!contains(e_, q.x, q.y)) return false;
    const auto [ix, iy] = cell(q.x, q.y);
    for (std::int64_t dx = -1; dx <= 1; ++dx)
      for (std::int64_t dy = -1; dy <= 1; ++dy) {
        auto it = grid_.find(key(ix + dx, iy + dy));
        if (it == grid_.end()) continue;
        for (std::size_t i : it->second) {
          const double ex = points_[i].x - q.x, ey = points_[i].y - q.y;
          if (ex * ex + ey * ey < sep_ * sep_) return false;
        }
      }
    grid_[key(ix, iy)].push_back(points_.size());
    points_.push_back(q);
    return true;
  }

  std::vector<Vec3> take() { return std::move(points_); }

 private:
  std::pair<std::int64_t, std::int64_t> cell(double x, double y) const {
    return {static_cast<std::int64_t>(std::floor((x - e_.x0) / sep_)),
            static_cast<std::int64_t>(std::floor((y - e_.y0) / sep_))};
  }
  static std::uint64_t key(std::int64_t ix, std::int64_t iy) {
    return (static_cast<std::uint64_t>(ix) << 32) ^ static_cast<std::uint64_t>(iy & 0xffffffff);
  }

  Extent e_;
  double sep_;
  std::vector<Vec3> points_;
  std::unordered_map<std::uint64_t, std::vector<std::size_t>> grid_;
};

// Corners, then the given crease points, then the boundary, then random points away from creases.
std::vector<Vec3> sample_common(const Extent& e, const SampleParams& sp, const std::vector<Vec3>& creases,
                                const std::function<double(double, double)>& height,
                                const std::function<double(double, double)>& crease_distance) {
  check_sampling(sp);
  Sampler out(e, sp.min_separation);
  auto at = [&](double x, double y) { return Vec3{x, y, height(x, y)}; };
  out.add(at(e.x0, e.y0));
  out.add(at(e.x1, e.y0));
  out.add(at(e.x1, e.y1));
  out.add(at(e.x0, e.y1));
  for (const Vec3& q : creases) out.add(q);

  // Boundary points keep the convex hull equal to the extent, so a TIN covers every grid sample.
  const auto nx = static_cast<int>(std::ceil((e.x1 - e.x0) / sp.boundary_spacing));
  const auto ny = static_cast<int>(std::ceil((e.y1 - e.y0) / sp.boundary_spacing));
  for (int k = 1; k < nx; ++k) {
    const double x = e.x0 + (e.x1 - e.x0) * k / nx;
    out.add(at(x, e.y0));
    out.add(at(x, e.y1));
  }
  for (int k = 1; k < ny; ++k) {
    const double y = e.y0 + (e.y1 - e.y0) * k / ny;
    out.add(at(e.x0, y));
    out.add(at(e.x1, y));
  }

  Rng rng(sp.seed);
  const double sx = e.x1 - e.x0, sy = e.y1 - e.y0;
  std::size_t kept = 0;
  const std::size_t max_draws = 100 * sp.n_random + 1000;
  for (std::size_t draw = 0; kept < sp.n_random; ++draw) {
    require(draw < max_draws, "cannot place n_random points at min_separation");
    // Two draws per candidate, always, so a rejection does not shift which numbers go to x and y.
    const double x = e.x0 + sx * rng.uniform();
    const double y = e.y0 + sy * rng.uniform();
    if (crease_distance(x, y) < sp.min_separation) continue;
    if (out.add(at(x, y))) ++kept;
  }
  return out.take();
}

}  // namespace

// ---------------------------------------------------------------------------------------------------
// Road terrain

namespace {

struct RoadFrame {
  double cx, cy;  // local extent centre
  double tx, ty;  // along the road
  double nx, ny;  // to the right of the road
  double p0x, p0y;  // local position of station 0 on the centreline
};

RoadFrame frame(const RoadParams& p) {
  RoadFrame f{};
  f.cx = 0.5 * p.size_x;
  f.cy = 0.5 * p.size_y;
  const double a = p.angle_deg * kDeg;
  f.tx = std::sin(a);
  f.ty = std::cos(a);
  f.nx = std::cos(a);
  f.ny = -std::sin(a);
  f.p0x = f.cx + p.offset * f.nx;
  f.p0y = f.cy + p.offset * f.ny;
  return f;
}

// The hillside in coordinates relative to the extent centre; |gradient| < 0.25 everywhere.
double hill_rel(double a, double b) {
  constexpr double two_pi = 2.0 * std::numbers::pi;
  const double plane = 100.0 + 0.04 * a - 0.01 * b;
  const double wave = 1.5 * std::sin(two_pi * a / 170.0 + 0.4) * std::cos(two_pi * b / 230.0 - 0.7);
  const double bump = 4.0 * std::exp(-((a - 10.0) * (a - 10.0) + (b + 40.0) * (b + 40.0)) / (2.0 * 25.0 * 25.0));
  const double dip = -2.5 * std::exp(-((a + 45.0) * (a + 45.0) + (b - 50.0) * (b - 50.0)) / (2.0 * 28.0 * 28.0));
  return plane + wave + bump + dip;
}

// Local position of (s, d).
void local_of(const RoadFrame& f, double s, double d, double& u, double& v) {
  u = f.p0x + s * f.tx + d * f.nx;
  v = f.p0y + s * f.ty + d * f.ny;
}

double hill_sd(const RoadFrame& f, double s, double d) {
  double u, v;
  local_of(f, s, d, u, v);
  return hill_rel(u - f.cx, v - f.cy);
}

double level_unscaled(const RoadParams& p, double s) { return p.level + p.grade * s; }

void check_road(const RoadParams& p) {
  require(p.size_x > 0 && p.size_y > 0, "extent sizes must be > 0");
  require(p.width > 0, "road width must be > 0");
  require(p.side_slope > 0, "side_slope must be > 0");
}

// World point of a crease, given its offset as a function of the station.
Vec3 crease_point(const RoadParams& p, const RoadFrame& f, double s, double d) {
  double u, v;
  local_of(f, s, d, u, v);
  const double x = p.origin_x + u, y = p.origin_y + v;
  return {x, y, road_height(p, x, y)};
}

}  // namespace

Extent extent(const RoadParams& p) { return make_extent(p.origin_x, p.origin_y, p.size_x, p.size_y); }

RoadCoords road_coords(const RoadParams& p, double x, double y) {
  const RoadFrame f = frame(p);
  const double rx = (x - p.origin_x) - f.p0x, ry = (y - p.origin_y) - f.p0y;
  return {rx * f.tx + ry * f.ty, rx * f.nx + ry * f.ny};
}

double hill_height(const RoadParams& p, double x, double y) {
  return p.z_scale * hill_rel((x - p.origin_x) - 0.5 * p.size_x, (y - p.origin_y) - 0.5 * p.size_y);
}

double road_level(const RoadParams& p, double s) { return p.z_scale * level_unscaled(p, s); }

double road_height(const RoadParams& p, double x, double y) {
  const RoadCoords c = road_coords(p, x, y);
  const double h = hill_rel((x - p.origin_x) - 0.5 * p.size_x, (y - p.origin_y) - 0.5 * p.size_y);
  const double r = level_unscaled(p, c.s);
  const double e = std::max(0.0, std::abs(c.d) - 0.5 * p.width) / p.side_slope;
  // clamp = cut (min with the rising embankment) above the road, fill (max with the falling one) below.
  return p.z_scale * std::clamp(h, r - e, r + e);
}

Vec3 road_point(const RoadParams& p, double s, double d) { return crease_point(p, frame(p), s, d); }

double cut_depth(const RoadParams& p, double s, int side) {
  const RoadFrame f = frame(p);
  return hill_sd(f, s, side * 0.5 * p.width) - level_unscaled(p, s);
}

double embankment_offset(const RoadParams& p, double s, int side) {
  check_road(p);
  const RoadFrame f = frame(p);
  const double half = 0.5 * p.width;
  const double r = level_unscaled(p, s);
  // g decreases strictly (the hill is much flatter than the embankment), so its root is unique.
  auto g = [&](double d) { return std::abs(hill_sd(f, s, side * d) - r) - (d - half) / p.side_slope; };
  if (g(half) <= 0) return half;
  double lo = half, hi = half + 1.0;
  for (int i = 0; g(hi) > 0; ++i) {
    require(i < 60, "embankment does not meet the hillside");
    lo = hi;
    hi = half + 2.0 * (hi - half);
  }
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    if (mid <= lo || mid >= hi) break;
    (g(mid) > 0 ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

std::vector<RoadCreaseLine> road_crease_lines(const RoadParams& p, double spacing) {
  check_road(p);
  require(spacing > 0, "crease spacing must be > 0");
  const RoadFrame f = frame(p);
  const Extent e = extent(p);
  const double half = 0.5 * p.width;

  // Station range of the centreline inside the extent (clip the line against the rectangle).
  double s_lo = -std::numeric_limits<double>::infinity(), s_hi = std::numeric_limits<double>::infinity();
  auto clip = [&](double p0, double t, double size) {
    if (std::abs(t) < 1e-15) return;
    double a = (0.0 - p0) / t, b = (size - p0) / t;
    if (a > b) std::swap(a, b);
    s_lo = std::max(s_lo, a);
    s_hi = std::min(s_hi, b);
  };
  clip(f.p0x, f.tx, p.size_x);
  clip(f.p0y, f.ty, p.size_y);
  require(s_lo < s_hi, "the road does not cross the extent");
  const double step = 0.25;
  double corner_margin = 0;  // how far the corners' stations reach beyond the centreline's
  for (const double u : {0.0, p.size_x})
    for (const double v : {0.0, p.size_y}) {
      const double s = (u - f.p0x) * f.tx + (v - f.p0y) * f.ty;
      corner_margin = std::max({corner_margin, s_lo - s, s - s_hi});
    }

  std::vector<RoadCreaseLine> lines;
  const RoadCrease kinds[4] = {RoadCrease::LeftEdge, RoadCrease::RightEdge, RoadCrease::LeftEmbankment,
                               RoadCrease::RightEmbankment};
  for (RoadCrease kind : kinds) {
    const int side = (kind == RoadCrease::LeftEdge || kind == RoadCrease::LeftEmbankment) ? -1 : 1;
    const bool edge = kind == RoadCrease::LeftEdge || kind == RoadCrease::RightEdge;
    auto offset = [&](double s) { return side * (edge ? half : embankment_offset(p, s, side)); };
    auto point = [&](double s) { return crease_point(p, f, s, offset(s)); };
    auto inside = [&](double s) {
      const Vec3 q = point(s);
      return contains(e, q.x, q.y);
    };
    // Crossing of the extent boundary between an outside and an inside station, snapped onto it.
    auto crossing = [&](double s_out, double s_in) {
      for (int i = 0; i < 200; ++i) {
        const double mid = 0.5 * (s_out + s_in);
        if (mid == s_out || mid == s_in) break;
        (inside(mid) ? s_in : s_out) = mid;
      }
      const Vec3 out = point(s_out);
      Vec3 q = point(s_in);
      // Exactly on the boundary, so the boundary points and this one are collinear, not a sliver.
      if (out.x < e.x0) q.x = e.x0;
      if (out.x > e.x1) q.x = e.x1;
      if (out.y < e.y0) q.y = e.y0;
      if (out.y > e.y1) q.y = e.y1;
      q.z = road_height(p, q.x, q.y);
      return std::pair{s_in, q};
    };

    // Every point of the extent has its station within the corners' range, so scanning that finds
    // every crossing at any size; never below 50 m, so the existing testdata keep their scan grid and bytes.
    const double margin = std::max(50.0, corner_margin + step);
    const int n_scan = static_cast<int>(std::ceil((s_hi - s_lo + 2 * margin) / step));
    int first = -1, last = -1;
    for (int k = 0; k <= n_scan; ++k)
      if (inside(s_lo - margin + k * step)) {
        if (first < 0) first = k;
        last = k;
      }
    if (first < 0) continue;  // this crease misses the extent
    require(first > 0 && last < n_scan, "crease line scan margin too small");
    const auto [s0, q0] = crossing(s_lo - margin + (first - 1) * step, s_lo - margin + first * step);
    const auto [s1, q1] = crossing(s_lo - margin + (last + 1) * step, s_lo - margin + last * step);

    RoadCreaseLine line{kind, {q0}};
    const int n = std::max(1, static_cast<int>(std::ceil((s1 - s0) / spacing)));
    for (int k = 1; k < n; ++k) {
      const Vec3 q = point(s0 + (s1 - s0) * k / n);
      if (contains(e, q.x, q.y)) line.points.push_back(q);
    }
    line.points.push_back(q1);
    lines.push_back(std::move(line));
  }
  return lines;
}

double distance_to_crease(const RoadParams& p, double x, double y) {
  const RoadCoords c = road_coords(p, x, y);
  const int side = c.d >= 0 ? 1 : -1;
  const double ad = std::abs(c.d);
  // The other side's creases are farther than this side's road edge, so one side is enough.
  return std::min(std::abs(ad - 0.5 * p.width), std::abs(ad - embankment_offset(p, c.s, side)));
}

BigRoad big_road(std::size_t n) {
  BigRoad b{RoadParams{}, kRoadSampling};
  const double grow = std::sqrt(static_cast<double>(n) / static_cast<double>(b.sampling.n_random));
  b.road.size_x *= grow;
  b.road.size_y *= grow;
  b.sampling.n_random = n;
  return b;
}

std::vector<Vec3> sample_road(const RoadParams& p, const SampleParams& s) {
  check_road(p);
  check_sampling(s);
  std::vector<Vec3> creases;
  for (const RoadCreaseLine& line : road_crease_lines(p, s.crease_spacing)) {
    const bool edge = line.kind == RoadCrease::LeftEdge || line.kind == RoadCrease::RightEdge;
    for (const Vec3& q : line.points) {
      // Where cut turns to fill the embankment line merges into the road edge: no sliver-thin strip.
      if (!edge && std::abs(road_coords(p, q.x, q.y).d) - 0.5 * p.width < s.min_separation) continue;
      creases.push_back(q);
    }
  }
  return sample_common(
      extent(p), s, creases, [&](double x, double y) { return road_height(p, x, y); },
      [&](double x, double y) { return distance_to_crease(p, x, y); });
}

// ---------------------------------------------------------------------------------------------------
// Roof terrain

namespace {

struct RoofFrame {
  double ca, sa;  // cos, sin of the axis angle
};

RoofFrame roof_frame(const RoofParams& p) { return {std::cos(p.angle_deg * kDeg), std::sin(p.angle_deg * kDeg)}; }

// Footprint coordinates (a along the axis, b across) of a world point.
void footprint_of(const RoofParams& p, const RoofFrame& f, double x, double y, double& a, double& b) {
  const double rx = (x - p.origin_x) - p.centre_x, ry = (y - p.origin_y) - p.centre_y;
  a = rx * f.ca + ry * f.sa;
  b = -rx * f.sa + ry * f.ca;
}

Vec3 roof_world(const RoofParams& p, const RoofFrame& f, double a, double b) {
  const double x = p.origin_x + (p.centre_x + a * f.ca - b * f.sa);
  const double y = p.origin_y + (p.centre_y + a * f.sa + b * f.ca);
  return {x, y, roof_height(p, x, y)};
}

void check_roof(const RoofParams& p) {
  require(p.size_x > 0 && p.size_y > 0, "extent sizes must be > 0");
  require(p.half_width > 0 && p.half_length >= p.half_width, "need half_length >= half_width > 0");
}

bool has_ridge(const RoofParams& p) { return p.half_length - p.half_width > 1e-9 * p.half_width; }

// Footprint coordinates of the crease segments.
struct Seg2 {
  double a0, b0, a1, b1;
};
std::vector<Seg2> roof_segments_ab(const RoofParams& p) {
  const double L = p.half_length, W = p.half_width, R = has_ridge(p) ? L - W : 0.0;
  std::vector<Seg2> segs;
  if (has_ridge(p)) segs.push_back({-R, 0, R, 0});
  segs.push_back({L, W, R, 0});
  segs.push_back({L, -W, R, 0});
  segs.push_back({-L, W, -R, 0});
  segs.push_back({-L, -W, -R, 0});
  segs.push_back({L, W, -L, W});
  segs.push_back({-L, W, -L, -W});
  segs.push_back({-L, -W, L, -W});
  segs.push_back({L, -W, L, W});
  return segs;
}

}  // namespace

Extent extent(const RoofParams& p) { return make_extent(p.origin_x, p.origin_y, p.size_x, p.size_y); }

double roof_height(const RoofParams& p, double x, double y) {
  double a, b;
  footprint_of(p, roof_frame(p), x, y, a, b);
  // Equal pitch on all four facets: height is proportional to the distance to the nearest eave.
  const double m = std::min(p.half_length - std::abs(a), p.half_width - std::abs(b));
  return p.ground + p.height / p.half_width * std::max(0.0, m);
}

RoofFacet roof_facet(const RoofParams& p, double x, double y) {
  double a, b;
  footprint_of(p, roof_frame(p), x, y, a, b);
  const double to_end = p.half_length - std::abs(a), to_side = p.half_width - std::abs(b);
  if (std::min(to_end, to_side) <= 0) return RoofFacet::Ground;
  if (to_side <= to_end) return b > 0 ? RoofFacet::SidePos : RoofFacet::SideNeg;
  return a > 0 ? RoofFacet::EndPos : RoofFacet::EndNeg;
}

std::vector<Vec3> roof_corners(const RoofParams& p) {
  check_roof(p);
  const RoofFrame f = roof_frame(p);
  const double L = p.half_length, W = p.half_width;
  std::vector<Vec3> c = {roof_world(p, f, L, W), roof_world(p, f, -L, W), roof_world(p, f, -L, -W),
                         roof_world(p, f, L, -W)};
  if (has_ridge(p)) {
    c.push_back(roof_world(p, f, L - W, 0));
    c.push_back(roof_world(p, f, -(L - W), 0));
  } else {
    c.push_back(roof_world(p, f, 0, 0));
  }
  return c;
}

std::vector<Segment> roof_crease_segments(const RoofParams& p) {
  check_roof(p);
  const RoofFrame f = roof_frame(p);
  std::vector<Segment> out;
  for (const Seg2& s : roof_segments_ab(p)) out.push_back({roof_world(p, f, s.a0, s.b0), roof_world(p, f, s.a1, s.b1)});
  return out;
}

double distance_to_crease(const RoofParams& p, double x, double y) {
  double a, b;
  footprint_of(p, roof_frame(p), x, y, a, b);
  double best = std::numeric_limits<double>::infinity();
  for (const Seg2& s : roof_segments_ab(p)) {
    const double da = s.a1 - s.a0, db = s.b1 - s.b0;
    const double len2 = da * da + db * db;
    const double t = len2 > 0 ? std::clamp(((a - s.a0) * da + (b - s.b0) * db) / len2, 0.0, 1.0) : 0.0;
    best = std::min(best, std::hypot(a - (s.a0 + t * da), b - (s.b0 + t * db)));
  }
  return best;
}

std::vector<Vec3> sample_hill(const RoadParams& p, bool grid) {
  const Extent e = extent(p);
  std::vector<Vec3> pts;
  if (grid) {
    for (double y = e.y0; y <= e.y1; y += 4)
      for (double x = e.x0; x <= e.x1; x += 4) pts.push_back({x, y, 0});
  } else {
    Rng rng(7);
    for (double t : {0.0, 1.0})
      for (double u = 0; u <= 1; u += 0.025) {
        pts.push_back({e.x0 + u * (e.x1 - e.x0), e.y0 + t * (e.y1 - e.y0), 0});
        pts.push_back({e.x0 + t * (e.x1 - e.x0), e.y0 + u * (e.y1 - e.y0), 0});
      }
    for (int k = 0; k < 4500; ++k) pts.push_back({rng.uniform(e.x0, e.x1), rng.uniform(e.y0, e.y1), 0});
  }
  for (Vec3& v : pts) v.z = hill_height(p, v.x, v.y);
  return pts;
}

std::vector<Vec3> sample_roof(const RoofParams& p, const SampleParams& s) {
  check_roof(p);
  check_sampling(s);
  const Extent e = extent(p);
  const RoofFrame f = roof_frame(p);
  std::vector<Vec3> creases = roof_corners(p);
  for (const Vec3& c : creases) require(contains(e, c.x, c.y), "the roof footprint must lie inside the extent");
  // Interior points only: the segment ends are the corners above, each emitted once.
  for (const Seg2& g : roof_segments_ab(p)) {
    const double len = std::hypot(g.a1 - g.a0, g.b1 - g.b0);
    const int n = std::max(1, static_cast<int>(std::ceil(len / s.crease_spacing)));
    for (int k = 1; k < n; ++k) {
      const double t = static_cast<double>(k) / n;
      creases.push_back(roof_world(p, f, g.a0 + t * (g.a1 - g.a0), g.b0 + t * (g.b1 - g.b0)));
    }
  }
  return sample_common(
      e, s, creases, [&](double x, double y) { return roof_height(p, x, y); },
      [&](double x, double y) { return distance_to_crease(p, x, y); });
}

RoofParams town_cell(const RoofParams& p, int n, double x, double y) {
  const auto index = [n](double local, double size) {
    return std::clamp(static_cast<int>(std::floor(local / size)), 0, n - 1);
  };
  RoofParams c = p;
  c.origin_x += p.size_x * index(x - p.origin_x, p.size_x);
  c.origin_y += p.size_y * index(y - p.origin_y, p.size_y);
  return c;
}

Extent town_extent(const RoofParams& p, int n) {
  return make_extent(p.origin_x, p.origin_y, n * p.size_x, n * p.size_y);
}

std::vector<Vec3> sample_town(const RoofParams& p, int n, const SampleParams& s) {
  require(n >= 1, "a town has at least one roof");
  std::vector<Vec3> out;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      RoofParams c = p;
      c.origin_x += i * p.size_x;
      c.origin_y += j * p.size_y;
      SampleParams cs = s;
      cs.seed += static_cast<std::uint64_t>(i * n + j);
      for (const Vec3& v : sample_roof(c, cs)) {
        const double x = v.x - c.origin_x, y = v.y - c.origin_y;
        if (std::min({x, y, c.size_x - x, c.size_y - y}) > 1e-6) out.push_back(v);
      }
    }
  return out;
}

// ---------------------------------------------------------------------------------------------------
// Terraces

namespace {

struct TerraceCoords {
  double w, v;  // across and along the terraces, from the origin
};
TerraceCoords terrace_coords(const TerraceParams& p, double x, double y) {
  const double c = std::cos(p.angle_deg * kDeg), s = std::sin(p.angle_deg * kDeg);
  const double u = x - p.origin_x, t = y - p.origin_y;
  return {c * u + s * t, -s * u + c * t};
}

}  // namespace

Extent extent(const TerraceParams& p) { return make_extent(p.origin_x, p.origin_y, p.size_x, p.size_y); }

double terrace_height(const TerraceParams& p, double x, double y) {
  const TerraceCoords c = terrace_coords(p, x, y);
  const double period = p.tread + p.riser, k = std::floor(c.w / period), f = c.w - k * period;
  return p.base + p.rise * (k + std::clamp((f - p.tread) / p.riser, 0.0, 1.0)) + p.grade * c.v;
}

double distance_to_crease(const TerraceParams& p, double x, double y) {
  const double period = p.tread + p.riser, w = terrace_coords(p, x, y).w;
  const double f = w - std::floor(w / period) * period;  // in [0, period): creases at 0, tread, period
  return std::min({f, std::abs(f - p.tread), period - f});
}

// ---------------------------------------------------------------------------------------------------
// Lidar-like samplings

std::vector<Vec3> sample_lidar(const Extent& e, std::size_t n, LidarPattern pattern, std::uint64_t seed,
                               const std::function<double(double, double)>& height) {
  require(n >= 3, "a lidar sampling needs at least 3 points");
  Rng rng(seed);
  const double sx = e.x1 - e.x0, sy = e.y1 - e.y0;
  auto at = [&](double x, double y) {
    x = std::round(x * 1000) / 1000, y = std::round(y * 1000) / 1000;  // as delivered: millimetres
    return Vec3{x, y, height(x, y)};
  };
  std::vector<Vec3> pts;
  pts.reserve(n);
  if (pattern == LidarPattern::Random) {
    while (pts.size() < n) {
      const double x = e.x0 + sx * rng.uniform(), y = e.y0 + sy * rng.uniform();
      pts.push_back(at(x, y));
    }
    return pts;
  }
  const double cell = std::sqrt(sx * sy / static_cast<double>(n));
  const auto nx = static_cast<std::size_t>(std::max(1.0, std::floor(sx / cell)));
  const auto ny = static_cast<std::size_t>(std::max(1.0, std::floor(sy / cell)));
  const double cx = sx / static_cast<double>(nx), cy = sy / static_cast<double>(ny);
  for (std::size_t j = 0; j < ny; ++j)
    for (std::size_t i = 0; i < nx; ++i) {
      const double x = e.x0 + cx * (static_cast<double>(i) + rng.uniform());
      const double y = e.y0 + cy * (static_cast<double>(j) + rng.uniform());
      pts.push_back(at(x, y));
    }
  return pts;
}

}  // namespace tinopt::terrains
