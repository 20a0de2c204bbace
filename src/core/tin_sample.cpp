#include "core/tin_sample.h"

#include <algorithm>
#include <cmath>

#include "core/fork_join.h"

namespace tinopt {

namespace {

// Nodes k of x0 + k d (inv_d = 1 / d) with a <= node <= b, as [lo, hi] clipped to [0, n). The slack of
// 1e-9 node spacings keeps a node that lies exactly on the bound despite the rounding; the exact inside
// test decides.
void node_range(double a, double b, double x0, double inv_d, std::size_t n, std::ptrdiff_t& lo, std::ptrdiff_t& hi) {
  double t0 = (a - x0) * inv_d, t1 = (b - x0) * inv_d;
  if (t0 > t1) std::swap(t0, t1);
  t0 = std::max(t0 - 1e-9, -1.0);  // clamped before the conversion, which would overflow far outside
  t1 = std::min(t1 + 1e-9, static_cast<double>(n));
  lo = std::max<std::ptrdiff_t>(0, static_cast<std::ptrdiff_t>(std::ceil(t0)));
  hi = std::min<std::ptrdiff_t>(static_cast<std::ptrdiff_t>(n) - 1, static_cast<std::ptrdiff_t>(std::floor(t1)));
}

// Writes triangle t into rows [j_lo, j_hi] of the grid (out holds rows from row0). A triangle a few nodes
// wide tests every node of its bounding box; a wider one narrows each row to the triangle's x extent at
// the row's y first, so big triangles cost little more than the nodes they cover.
template <class T>
void scan_triangle(const Tin& tin, Index t, const Grid& g, std::ptrdiff_t j_lo, std::ptrdiff_t j_hi, T* out,
                   std::size_t row0) {
  const Triangle& tri = tin.triangles[t];
  const Vec3 &a = tin.vertices[tri[0]], &b = tin.vertices[tri[1]], &c = tin.vertices[tri[2]];
  std::ptrdiff_t r0, r1;
  node_range(std::min({a.y, b.y, c.y}), std::max({a.y, b.y, c.y}), g.y0, 1 / g.dy, g.ny, r0, r1);
  r0 = std::max(r0, j_lo);
  r1 = std::min(r1, j_hi);
  if (r0 > r1) return;
  const double lo_x = std::min({a.x, b.x, c.x}), hi_x = std::max({a.x, b.x, c.x});
  std::ptrdiff_t c0, c1;
  const double inv_dx = 1 / g.dx;
  node_range(lo_x, hi_x, g.x0, inv_dx, g.nx, c0, c1);
  if (c0 > c1) return;
  // Barycentric weights from edge functions in coordinates relative to a (keeps UTM digits).
  const double bx = b.x - a.x, by = b.y - a.y, cx = c.x - a.x, cy = c.y - a.y;
  const double det = bx * cy - by * cx;
  if (det == 0) return;
  const double inv = 1 / det;
  const double bz = b.z - a.z, cz = c.z - a.z;
  const Vec3* corner[3] = {&a, &b, &c};
  const bool narrow = c1 - c0 < 4;
  // Slack on each row's x extent for the rounding of the edge crossings (a few ulps of the coordinates);
  // the barycentric test below is the one that decides.
  const double tol = 1e-13 * (std::abs(lo_x) + std::abs(hi_x)) + 1e-9 * std::abs(g.dx);
  const double eps = 1e-12;  // relative slack: nodes exactly on an edge are not lost between triangles
  for (std::ptrdiff_t j = r0; j <= r1; ++j) {
    const double y = g.y0 + static_cast<double>(j) * g.dy;
    std::ptrdiff_t i0 = c0, i1 = c1;
    if (!narrow) {
      double xl = INFINITY, xr = -INFINITY;  // the triangle's x extent on this row
      for (int e = 0; e < 3; ++e) {
        const Vec3 &p = *corner[e], &q = *corner[e == 2 ? 0 : e + 1];
        if ((y < p.y && y < q.y) || (y > p.y && y > q.y)) continue;
        if (p.y == q.y) {
          xl = std::min({xl, p.x, q.x});
          xr = std::max({xr, p.x, q.x});
        } else {
          const double x = p.x + (y - p.y) * (q.x - p.x) / (q.y - p.y);
          xl = std::min(xl, x);
          xr = std::max(xr, x);
        }
      }
      if (!(xl <= xr)) continue;
      node_range(xl - tol, xr + tol, g.x0, inv_dx, g.nx, i0, i1);
    }
    const double py = y - a.y;
    T* row = out + (static_cast<std::size_t>(j) - row0) * g.nx;
    for (std::ptrdiff_t i = i0; i <= i1; ++i) {
      const double px = g.x0 + static_cast<double>(i) * g.dx - a.x;
      const double u = (px * cy - py * cx) * inv;  // weight of b
      const double v = (bx * py - by * px) * inv;  // weight of c
      if (u < -eps || v < -eps || u + v > 1 + eps) continue;
      row[i] = static_cast<T>(a.z + u * bz + v * cz);
    }
  }
}

}  // namespace

RowSpan triangle_rows(const Tin& tin, Index t, const Grid& g) {
  const Triangle& tri = tin.triangles[t];
  const double y0 = tin.vertices[tri[0]].y, y1 = tin.vertices[tri[1]].y, y2 = tin.vertices[tri[2]].y;
  RowSpan s;
  if (g.ny == 0 || g.nx == 0) return s;
  node_range(std::min({y0, y1, y2}), std::max({y0, y1, y2}), g.y0, 1 / g.dy, g.ny, s.first, s.last);
  return s;
}

std::vector<double> sample_grid(const Tin& tin, const Grid& g) {
  std::vector<double> z(g.nx * g.ny, std::numeric_limits<double>::quiet_NaN());
  if (g.nx == 0 || g.ny == 0) return z;
  const auto last = static_cast<std::ptrdiff_t>(g.ny) - 1;
  const std::size_t nt = tin.triangles.size();
  const bool split = worth_two_threads(nt);
  // A large TIN in two halves of its triangles, the second into a grid of its own: a node takes the value of
  // the last triangle that covers it, as on one thread, so it comes from the second half when that covers it.
  std::vector<double> second(split ? z.size() : 0, std::numeric_limits<double>::quiet_NaN());
  in_halves(split, [&](int part) {
    const HalfRange range = half_of(nt, part, split);
    double* out = part == 0 ? z.data() : second.data();
    for (std::size_t t = range.begin; t < range.end; ++t) scan_triangle(tin, static_cast<Index>(t), g, 0, last, out, 0);
  });
  for (std::size_t k = 0; k < second.size(); ++k)
    if (!std::isnan(second[k])) z[k] = second[k];
  return z;
}

std::vector<double> sample_grid(const Tin& tin, const Grid& g, std::span<const Index> triangles) {
  std::vector<double> z(g.nx * g.ny, std::numeric_limits<double>::quiet_NaN());
  if (g.nx == 0 || g.ny == 0) return z;
  const auto last = static_cast<std::ptrdiff_t>(g.ny) - 1;
  for (const Index t : triangles) scan_triangle(tin, t, g, 0, last, z.data(), 0);
  return z;
}

GridPair sample_grids(const Tin& a, const Tin& b, const Grid& g) {
  // Both allocated here: memory a second thread allocates comes from an arena of its own, not from what
  // the earlier stages freed, and would add to the peak.
  GridPair p{std::vector<double>(g.nx * g.ny, std::numeric_limits<double>::quiet_NaN()),
             std::vector<double>(g.nx * g.ny, std::numeric_limits<double>::quiet_NaN())};
  if (g.nx == 0 || g.ny == 0) return p;
  const auto last = static_cast<std::ptrdiff_t>(g.ny) - 1;
  auto fill = [&](const Tin& tin, std::vector<double>& z) {
    for (std::size_t t = 0; t < tin.triangles.size(); ++t) scan_triangle(tin, static_cast<Index>(t), g, 0, last, z.data(), 0);
  };
  const bool split = worth_two_threads(a.triangles.size() + b.triangles.size());
  in_halves(split, [&](int k) {
    if (k == 0) fill(a, p.a);
    if (k == 1 || !split) fill(b, p.b);  // one thread: both here
  });
  return p;
}

void sample_rows(const Tin& tin, const Grid& g, std::span<const Index> triangles, std::size_t row0,
                 std::size_t rows, float* out) {
  if (g.nx == 0 || rows == 0) return;
  const auto lo = static_cast<std::ptrdiff_t>(row0), hi = static_cast<std::ptrdiff_t>(row0 + rows) - 1;
  for (const Index t : triangles) scan_triangle(tin, t, g, lo, hi, out, row0);
}

}  // namespace tinopt
