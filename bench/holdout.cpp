// Hold-out cross-validation on real lidar, where there is no true surface: withhold 10 % of the ground
// points, build the TIN from the rest, and measure how well Delaunay, greedy and annealed (defaults) TINs
// predict z at the withheld points. Checks "on smooth real DEMs the optimised TIN is never worse than
// Delaunay". Errors are in the file's vertical units (US ft for the shared LAS files). Prints Markdown.
//   build/bench/tinopt_holdout [LAS_DIR [FOLDS]]   LAS_DIR default: the shared data's las/ folder;
//   FOLDS 1 (default): one 10 % hold-out; 10: every point held out once (10-fold cross-validation)
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "triangulate/delaunay.h"
#include "core/error.h"
#include "io/las_reader.h"
#include "optimize/optimize.h"
#include "core/rng.h"
#include "terrains.h"
#include "core/validate.h"

namespace {

using namespace tinopt;

constexpr std::size_t kMinPoints = 500;  // fewer ground points than this: too few to say anything
constexpr std::uint64_t kSplitSeed = 2024;

struct Case {
  std::string name, units, note;
  std::vector<Vec3> points;
};

// Triangles bucketed on a uniform grid by their XY bounding box: enough point location for a benchmark.
class Locator {
 public:
  explicit Locator(const Tin& tin) : tin_(tin) {
    x0_ = y0_ = INFINITY;
    double x1 = -INFINITY, y1 = -INFINITY;
    for (const Vec3& v : tin.vertices)
      x0_ = std::min(x0_, v.x), y0_ = std::min(y0_, v.y), x1 = std::max(x1, v.x), y1 = std::max(y1, v.y);
    // about one triangle per cell
    cell_ = std::max(std::sqrt((x1 - x0_) * (y1 - y0_) / static_cast<double>(tin.triangles.size())), 1e-9);
    nx_ = static_cast<std::size_t>((x1 - x0_) / cell_) + 1, ny_ = static_cast<std::size_t>((y1 - y0_) / cell_) + 1;
    buckets_.resize(nx_ * ny_);
    for (std::size_t t = 0; t < tin.triangles.size(); ++t) {
      double lx = INFINITY, ly = INFINITY, hx = -INFINITY, hy = -INFINITY;
      for (Index v : tin.triangles[t]) {
        const Vec3& p = tin.vertices[v];
        lx = std::min(lx, p.x), ly = std::min(ly, p.y), hx = std::max(hx, p.x), hy = std::max(hy, p.y);
      }
      for (std::size_t j = row(ly); j <= row(hy); ++j)
        for (std::size_t i = col(lx); i <= col(hx); ++i) buckets_[j * nx_ + i].push_back(static_cast<Index>(t));
    }
  }

  // Linear z of the TIN at (x, y); NaN outside it. Takes the candidate the point is deepest inside, so a
  // point on an edge (or a rounding hair outside both triangles) still gets a value.
  double z_at(double x, double y) const {
    if (x < x0_ || y < y0_) return NAN;
    const std::size_t i = col(x), j = row(y);
    if (i >= nx_ || j >= ny_) return NAN;
    double best = -INFINITY, z = NAN;
    for (Index t : buckets_[j * nx_ + i]) {
      const Vec3 &a = tin_.vertices[tin_.triangles[t][0]], &b = tin_.vertices[tin_.triangles[t][1]],
                 &c = tin_.vertices[tin_.triangles[t][2]];
      const double d = (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
      if (d == 0) continue;
      const double u = ((b.x - x) * (c.y - y) - (b.y - y) * (c.x - x)) / d;  // weight of a
      const double v = ((c.x - x) * (a.y - y) - (c.y - y) * (a.x - x)) / d;  // weight of b
      const double w = 1 - u - v;
      if (std::min({u, v, w}) > best) best = std::min({u, v, w}), z = u * a.z + v * b.z + w * c.z;
    }
    return best >= -1e-9 ? z : NAN;
  }

 private:
  std::size_t col(double x) const { return static_cast<std::size_t>((x - x0_) / cell_); }
  std::size_t row(double y) const { return static_cast<std::size_t>((y - y0_) / cell_); }
  const Tin& tin_;
  double x0_, y0_, cell_;
  std::size_t nx_, ny_;
  std::vector<std::vector<Index>> buckets_;
};

struct Score {
  double sq = 0, abs = 0;  // sums over the held-out points scored
  std::size_t n = 0, skipped = 0;
  double rmse() const { return n ? std::sqrt(sq / static_cast<double>(n)) : NAN; }
  double mae() const { return n ? abs / static_cast<double>(n) : NAN; }
};

void score(const Tin& tin, const std::vector<Vec3>& held_out, Score& s) {
  const Locator loc(tin);
  for (const Vec3& p : held_out) {
    const double z = loc.z_at(p.x, p.y);
    if (std::isnan(z)) {
      ++s.skipped;
      continue;
    }
    s.sq += (z - p.z) * (z - p.z), s.abs += std::abs(z - p.z), ++s.n;
  }
}

// Ground (class 2) points; a file without any gets all non-noise, non-withheld points instead.
bool las_case(const std::filesystem::path& path, Case& c) {
  LasReadOptions ground;
  ground.classes = {2};
  LasReadStats stats;
  PointCloud cloud = read_las_points(path.string(), ground, &stats);
  c.name = path.filename().string();
  c.units = stats.crs.find("oot") != std::string::npos ? "ft" : "file units";  // "foot", "Foot", "US survey foot"
  if (cloud.points.empty()) {
    cloud = read_las_points(path.string());
    c.note = "no class 2: all non-noise points";
  }
  c.points = std::move(cloud.points);
  if (c.points.size() >= kMinPoints) return true;
  std::printf("<!-- %s skipped: %zu ground points of %llu -->\n", c.name.c_str(), c.points.size(),
              static_cast<unsigned long long>(stats.records));
  return false;
}

// The smooth hillside of the quality benchmark: boundary ring + 4500 random points, or a 4 m grid.
Case hill_case(bool grid) {
  return {grid ? "synthetic hill, 4 m grid" : "synthetic hill, 4500 random", "m", "",
          terrains::sample_hill(terrains::RoadParams{}, grid)};
}

// folds = 1: hold out fold 0 only (10 %); folds = 10: full 10-fold cross-validation, errors pooled.
void run(const Case& c, int folds) {
  // Fixed-seed Fisher-Yates shuffle, then point i is in fold i % 10: the split is reproducible.
  std::vector<Vec3> pts = c.points;
  Rng rng(kSplitSeed);
  for (std::size_t i = pts.size() - 1; i > 0; --i)
    std::swap(pts[i], pts[rng.below(static_cast<std::uint32_t>(i + 1))]);
  Score s[3];
  double f[3] = {0, 0, 0};  // mean F after / before over the folds
  bool valid = true;
  std::size_t used = 0, held = 0;
  const Strategy strategies[3] = {Strategy::None, Strategy::Greedy, Strategy::Anneal};
  for (int fold = 0; fold < folds; ++fold) {
    std::vector<Vec3> train, held_out;
    for (std::size_t i = 0; i < pts.size(); ++i)
      (i % 10 == static_cast<std::size_t>(fold) ? held_out : train).push_back(pts[i]);
    used += train.size(), held += held_out.size();
    const Tin delaunay = triangulate(std::move(train)).tin;
    for (int k = 0; k < 3; ++k) {
      Tin tin = delaunay;
      OptimizeOptions o;  // defaults: F^c, gamma 4, adaptive schedule and seed
      o.strategy = strategies[k];
      const OptimizeReport r = optimize(tin, o);
      f[k] += (r.energy_before > 0 ? r.energy_after / r.energy_before : 1.0) / folds;
      valid = valid && validate(tin).ok;
      score(tin, held_out, s[k]);
    }
  }
  // Every TIN of a fold has the same vertices and hull, so the skipped count is the same for all three.
  std::printf("| %s%s | %s | %zu | %zu | %zu | %.4f | %.4f | %.4f | %+.1f%% | %.4f | %.4f | %.4f | %+.1f%% "
              "| %.3f | %.3f | %s |\n",
              c.name.c_str(), c.note.empty() ? "" : (" (" + c.note + ")").c_str(), c.units.c_str(), used / folds,
              held, s[0].skipped, s[0].rmse(), s[1].rmse(), s[2].rmse(), 100 * (s[2].rmse() / s[0].rmse() - 1),
              s[0].mae(), s[1].mae(), s[2].mae(), 100 * (s[2].mae() / s[0].mae() - 1), f[1], f[2],
              valid ? "yes" : "NO");
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  const std::filesystem::path dir = argc > 1 ? argv[1] : TINOPT_SHARED_DATA_DIR "/las";
  const int folds = argc > 2 ? std::clamp(std::atoi(argv[2]), 1, 10) : 1;
  std::vector<std::filesystem::path> files;
  if (std::filesystem::is_directory(dir))
    for (const auto& e : std::filesystem::directory_iterator(dir))
      if (e.path().extension() == ".las") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  if (files.empty()) std::printf("No .las files in %s: only the synthetic cases are run.\n\n", dir.string().c_str());

  std::printf("| data | z units | points used | held out | skipped (outside hull) | RMSE Delaunay | RMSE greedy | "
              "RMSE anneal | anneal vs Delaunay | MAE Delaunay | MAE greedy | MAE anneal | anneal vs Delaunay | "
              "F after/before greedy | F after/before anneal | valid |\n");
  std::printf("|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|\n");
  for (const auto& path : files) {
    Case c;
    try {
      if (las_case(path, c)) run(c, folds);
    } catch (const Error& e) {
      std::printf("<!-- %s: %s -->\n", path.filename().string().c_str(), e.what());
    }
  }
  run(hill_case(false), folds);
  run(hill_case(true), folds);
}
