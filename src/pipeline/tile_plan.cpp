// tiles plan: the inputs read once, spilled, cut into tiles, each written with its cell index.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <map>
#include <memory>

#include "contour/contour_interval.h"
#include "core/error.h"
#include "core/predicates.h"
#include "crs/crs.h"
#include "crs/frame.h"
#include "io/atomic_file.h"
#include "io/cleanup.h"
#include "pipeline/json_integer.h"
#include "pipeline/run_outputs.h"
#include "pipeline/tile_files.h"
#include "pipeline/stages.h"
#include "pipeline/tile_grid.h"
#include "pipeline/tile_source.h"
#include "pipeline/tiles.h"

namespace tinopt {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// The largest of 1, 2, 2.5, 5 x 10^k not above v: tile edges users can read off a map.
double nice_floor(double v) {
  const double p = std::pow(10.0, std::floor(std::log10(v)));
  for (double m : {5.0, 2.5, 2.0, 1.0})
    if (m * p <= v) return m * p;
  return p;
}

void check_options(const TilePlanOptions& o) {
  const RunOptions& r = o.run;
  if (o.tile_size < 0 || !std::isfinite(o.tile_size)) throw Error("tiles: --tile-size must be positive");
  if (o.halo < 0 || !std::isfinite(o.halo)) throw Error("tiles: --halo must be positive");
  if (r.levels.interval < 0) throw Error("the contour interval must be positive");
}

// The job folder, emptied of an older job when overwrite allows it.
void prepare_job_dir(const TilePlanOptions& o) {
  const fs::path dir(o.job_dir);
  std::error_code ec;
  if (fs::exists(dir, ec) && !fs::is_empty(dir, ec)) {
    if (!o.overwrite)
      throw Error(o.job_dir + ": exists and is not empty (give --overwrite to replace the job in it)");
    if (!fs::exists(dir / "manifest.json") && !fs::exists(dir / "tiles"))
      throw Error(o.job_dir + ": holds files that are not a tinopt tiles job; refusing to replace them");
    for (const char* name : {"manifest.json", "tiles", "results", ".plan", "slurm", "parallel.log", "constraints.bin"})
      fs::remove_all(dir / name, ec);
  }
  fs::create_directories(dir / "tiles", ec);
  if (ec) throw Error(o.job_dir + ": cannot create: " + ec.message());
}

// Andrew's monotone chain: the convex hull of `p`, counter-clockwise, without collinear points.
std::vector<Vec3> convex_hull(std::vector<Vec3> p) {
  std::sort(p.begin(), p.end(), [](const Vec3& a, const Vec3& b) { return a.x != b.x ? a.x < b.x : a.y < b.y; });
  if (p.size() < 3) return p;
  std::vector<Vec3> h(2 * p.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && orient2d(h[k - 2], h[k - 1], p[i]) <= 0) --k;
    h[k++] = p[i];
  }
  for (std::size_t i = p.size() - 1, t = k + 1; i-- > 0;) {
    while (k >= t && orient2d(h[k - 2], h[k - 1], p[i]) <= 0) --k;
    h[k++] = p[i];
  }
  h.resize(k - 1);
  return h;
}

struct Spill {
  std::vector<Vec3> hull;  // of every point: tiles run checks its own boundary against it
  std::size_t points = 0;
  double xmin = HUGE_VAL, ymin = HUGE_VAL, zmin = HUGE_VAL, xmax = -HUGE_VAL, ymax = -HUGE_VAL, zmax = -HUGE_VAL;
  std::string crs;
  GeometryFrame frame;  // lon/lat: from the extent of every input; otherwise from the first CRS a file has
  json files = json::array();
  std::vector<ConstraintLine> outline;  // a single raster input's valid-pixel outline, in its CRS
};

json frame_json(const GeometryFrame& f) {
  const MetricFrame& m = f.metric;
  return {{"geographic", f.geographic},
          {"z_scale", f.z_scale},
          {"note", f.note},
          {"units_note", f.units_note},
          {"metric", {{"kind", static_cast<int>(m.kind)},
                      {"zone", m.zone},
                      {"northp", m.northp},
                      {"lon0", m.lon0},
                      {"z_scale", m.z_scale},
                      {"a", m.ellipsoid.a},
                      {"f", m.ellipsoid.f}}}};
}

GeometryFrame frame_from_json(const json& j, const std::string& crs) {
  GeometryFrame f;
  f.crs = crs;
  f.geographic = j.at("geographic").get<bool>();
  f.z_scale = j.at("z_scale").get<double>();
  f.note = j.at("note").get<std::string>();
  f.units_note = j.at("units_note").get<std::string>();
  const json& m = j.at("metric");
  const int kind = json_integer<int>(m, "kind", "frame");
  if (kind < 0 || kind > 2) throw Error("bad metric frame kind " + std::to_string(kind));
  f.metric.kind = static_cast<MetricFrame::Kind>(kind);
  f.metric.zone = json_integer<int>(m, "zone", "frame");
  f.metric.northp = m.at("northp").get<bool>();
  f.metric.lon0 = m.at("lon0").get<double>();
  f.metric.z_scale = m.at("z_scale").get<double>();
  f.metric.ellipsoid = {m.at("a").get<double>(), m.at("f").get<double>()};
  return f;
}

// Lon/lat input: the points as read, beside the spill and each part, so the outputs get them back bit for bit.
fs::path lonlat_path(const fs::path& p) { return fs::path(p.string() + ".lonlat"); }

// The points of one input (or part of one) in the geometry frame, onto the spill: bounds and hull on the way.
void add_framed(Spill& s, std::ofstream& out, const fs::path& spill_path, const std::vector<Vec3>& points) {
  for (const Vec3& p : points) {
    s.xmin = std::min(s.xmin, p.x), s.xmax = std::max(s.xmax, p.x);
    s.ymin = std::min(s.ymin, p.y), s.ymax = std::max(s.ymax, p.y);
  }
  std::vector<Vec3> both = s.hull;
  both.insert(both.end(), points.begin(), points.end());
  s.hull = convex_hull(std::move(both));
  out.write(reinterpret_cast<const char*>(points.data()), static_cast<std::streamsize>(points.size() * sizeof(Vec3)));
  if (!out) throw Error(spill_path.string() + ": cannot write (disk full?)");
}

// Pass 1: every input once, appended to one spill file in runs of about 1 M points as it is read (text, LAS and
// LAZ; a raster or an OGR layer whole), so that no file is held whole; bounds and the CRS on the way. The frame is `run`'s:
// that of the first CRS any input has (a file without one is taken to be in it). Until a file names one, the
// points go to the spill as read (the frame of no CRS); a CRS that changes them (lon/lat, or a z unit to
// scale) sends those points back to wait beside it. Lon/lat points all wait there, since their metric
// frame is chosen from the extent of all of them, known once the last one is read. The waiting points
// are then projected into the spill in runs of 1 M points, in input order.
Spill spill_inputs(const TilePlanOptions& o, const fs::path& spill_path, const StageHooks& hooks) {
  Spill s;
  std::ofstream out(spill_path, std::ios::binary), lonlat(lonlat_path(spill_path), std::ios::binary);
  if (!out || !lonlat) throw Error(spill_path.string() + ": cannot create");
  const ProgressFn bar = hooks.progress ? hooks.progress("Reading points") : ProgressFn{};
  const FrameOptions framing{.verb = "triangulated and optimised"};
  PointReadReport report;
  LonLatExtent extent;
  bool decided = false;     // a file named the CRS
  bool geographic = false;  // and it is lon/lat
  std::string first_with_points;
  std::vector<std::pair<std::string, std::size_t>> before, waiting;  // files (and their points) read before the
                                                                     // CRS was known, and those that wait
  std::size_t waiting_points = 0;
  // The waiting points, in runs of 1 M: to `use`, in order, with the file they came from.
  auto read_waiting = [&](const std::function<void(std::vector<Vec3>&, const std::string&)>& use) {
    lonlat.flush();
    if (!lonlat) throw Error(spill_path.string() + ": cannot write (disk full?)");
    std::ifstream in(lonlat_path(spill_path), std::ios::binary);
    std::vector<Vec3> run;
    for (const auto& [path, n] : waiting)
      for (std::size_t done = 0; done < n; done += run.size()) {
        run.resize(std::min(n - done, kPointRun));
        in.read(reinterpret_cast<char*>(run.data()), static_cast<std::streamsize>(run.size() * sizeof(Vec3)));
        if (!in) throw Error(lonlat_path(spill_path).string() + ": cannot read back what was written");
        use(run, path);
      }
  };
  auto project_waiting = [&] {
    if (waiting.empty()) return;
    const ProgressFn projecting = hooks.progress ? hooks.progress("Projecting into the metric frame") : ProgressFn{};
    std::size_t done = 0;
    read_waiting([&](std::vector<Vec3>& run, const std::string&) {
      to_frame(s.frame, run);
      add_framed(s, out, spill_path, run);
      done += run.size();
      if (projecting) projecting(static_cast<double>(done) / static_cast<double>(waiting_points));
    });
    waiting.clear();
  };
  // The points spilled before the CRS was known wait beside the spill, which starts again.
  auto send_back = [&] {
    if (before.empty()) return;
    out.close(), lonlat.close();
    std::error_code ec;
    fs::rename(spill_path, lonlat_path(spill_path), ec);
    if (ec) throw Error(spill_path.string() + ": cannot rename: " + ec.message());
    out.open(spill_path, std::ios::binary | std::ios::trunc);
    lonlat.open(lonlat_path(spill_path), std::ios::binary | std::ios::app);
    if (!out || !lonlat) throw Error(spill_path.string() + ": cannot create");
    s.hull.clear();
    s.xmin = s.ymin = HUGE_VAL, s.xmax = s.ymax = -HUGE_VAL;
    waiting = before;
    for (const auto& [path, n] : before) waiting_points += n;
  };
  for_each_point_file(
      o.run.inputs, o.run.read,
      [&](std::size_t, PointCloud&& cloud, const InputFileReport& file, bool last) {
        if (last) s.outline = std::move(cloud.outline);  // for_each_point_file keeps it only for a single input
        // z in the inputs' unit, for the contour levels; x, y, z then in the geometry frame, where the tiles work.
        for (const Vec3& p : cloud.points) s.zmin = std::min(s.zmin, p.z), s.zmax = std::max(s.zmax, p.z);
        if (first_with_points.empty() && !cloud.points.empty()) first_with_points = file.path;
        if (!decided && !cloud.crs.empty()) {
          decided = true;
          s.crs = cloud.crs;
          geographic = crs_is_geographic(s.crs);
          if (!geographic) s.frame = geometry_frame(s.crs, extent, framing);
          if (geographic || s.frame.z_scale != 1) send_back();
          if (geographic)
            read_waiting([&](std::vector<Vec3>& run, const std::string& path) { extent.add(run, path + ": point"); });
          else
            project_waiting();
        }
        if (geographic) {
          extent.add(cloud.points, file.path + ": point");
          lonlat.write(reinterpret_cast<const char*>(cloud.points.data()),
                       static_cast<std::streamsize>(cloud.points.size() * sizeof(Vec3)));
          if (!lonlat) throw Error(spill_path.string() + ": cannot write (disk full?)");
          waiting.push_back({file.path, cloud.points.size()});
          waiting_points += cloud.points.size();
        } else {
          to_frame(s.frame, cloud.points);
          add_framed(s, out, spill_path, cloud.points);
          if (!decided) before.push_back({file.path, cloud.points.size()});
        }
        s.points += cloud.points.size();
        if (!last) return;
        for (const std::string& w : file.warnings)
          if (hooks.warning) hooks.warning(file.path + ": " + w);
        s.files.push_back(input_file_json(file));
      },
      &report, bar, true);
  if (hooks.step_done) hooks.step_done();
  if (s.points < 3) throw Error(o.run.inputs.front() + (o.run.inputs.size() > 1 ? " and the other inputs" : "") +
                                ": need at least 3 points to triangulate, got " + std::to_string(s.points));
  if (geographic) {
    s.frame = geometry_frame(s.crs, extent, framing);
    const std::string from = o.run.inputs.size() > 1 ? "all " + std::to_string(o.run.inputs.size()) + " inputs" : first_with_points;
    if (hooks.message) hooks.message(s.frame.note + " (chosen from " + from + ")");
    project_waiting();
    if (hooks.step_done) hooks.step_done();
  }
  if (hooks.message && !s.frame.units_note.empty()) hooks.message("note: " + s.frame.units_note);
  out.close();
  if (!out) throw Error(spill_path.string() + ": cannot write (disk full?)");
  return s;
}

// Pass 2: the spill, in order, into one part file per tile (input order kept within a tile); with lon/lat
// input the originals likewise.
std::map<TileKey, std::size_t> cut_spill(const fs::path& spill_path, const fs::path& parts, const TileGrid& grid,
                                         const StageHooks& hooks, std::size_t total, bool geographic) {
  std::ifstream in(spill_path, std::ios::binary), in_ll(lonlat_path(spill_path), std::ios::binary);
  std::map<TileKey, std::vector<Vec3>> buffers, buffers_ll;
  std::map<TileKey, std::size_t> counts;
  std::size_t buffered = 0, done = 0;
  auto append = [](const fs::path& path, const std::vector<Vec3>& b) {
    std::ofstream part(path, std::ios::binary | std::ios::app);
    part.write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(b.size() * sizeof(Vec3)));
    if (!part) throw Error(path.string() + ": cannot write (disk full?)");
  };
  // Emptied; a large buffer also freed, so that the cap below holds for the memory and not only the points.
  auto empty = [](std::vector<Vec3>& b) {
    if (b.capacity() > (std::size_t{1} << 16)) std::vector<Vec3>().swap(b);
    else b.clear();
  };
  auto flush = [&](const TileKey& key) {
    std::vector<Vec3>& b = buffers[key];
    if (b.empty()) return;
    append(parts / part_name(key), b);
    if (geographic) append(lonlat_path(parts / part_name(key)), buffers_ll[key]), empty(buffers_ll[key]);
    buffered -= b.size();
    empty(b);
  };
  const ProgressFn bar = hooks.progress ? hooks.progress("Cutting into tiles") : ProgressFn{};
  std::vector<Vec3> chunk(std::size_t{1} << 20), chunk_ll(geographic ? chunk.size() : 0);
  while (in) {
    in.read(reinterpret_cast<char*>(chunk.data()), static_cast<std::streamsize>(chunk.size() * sizeof(Vec3)));
    const std::size_t n = static_cast<std::size_t>(in.gcount()) / sizeof(Vec3);
    if (geographic) {
      in_ll.read(reinterpret_cast<char*>(chunk_ll.data()), static_cast<std::streamsize>(n * sizeof(Vec3)));
      if (static_cast<std::size_t>(in_ll.gcount()) != n * sizeof(Vec3)) throw Error(spill_path.string() + ": cannot read back");
    }
    for (std::size_t k = 0; k < n; ++k) {
      const TileKey key = grid.tile_of(chunk[k].x, chunk[k].y);
      buffers[key].push_back(chunk[k]);
      if (geographic) buffers_ll[key].push_back(chunk_ll[k]);
      ++counts[key];
      // Keep at most 4 M points (96 MB) in the buffers, as pass 1 keeps a run: flush the fullest tiles.
      if (++buffered >= (std::size_t{1} << 22))
        for (auto& [k2, b] : buffers)
          if (b.size() >= (std::size_t{1} << 12) || buffered >= (std::size_t{1} << 21)) flush(k2);
    }
    done += n;
    if (bar && total) bar(static_cast<double>(done) / static_cast<double>(total));
  }
  for (auto& [key, b] : buffers) flush(key);
  if (hooks.step_done) hooks.step_done();
  return counts;
}

// Pass 3: each tile's part sorted by cell (stably) and written with its index; the originals in the same order.
void write_tile(const fs::path& part_path, const std::string& out_path, const TileGrid& grid, const TileKey& key,
                std::size_t n, bool geographic) {
  auto read_part = [&](const fs::path& path) {
    std::vector<Vec3> points(n);
    std::ifstream in(path, std::ios::binary);
    in.read(reinterpret_cast<char*>(points.data()), static_cast<std::streamsize>(n * sizeof(Vec3)));
    if (static_cast<std::size_t>(in.gcount()) != n * sizeof(Vec3)) throw Error(path.string() + ": cannot read back");
    return points;
  };
  const std::vector<Vec3> points = read_part(part_path);
  std::vector<std::uint64_t> counts(kTileCells * kTileCells, 0);
  std::vector<std::uint32_t> cell(n);
  for (std::size_t k = 0; k < n; ++k) {
    cell[k] = static_cast<std::uint32_t>(grid.cell_in_tile(key, points[k].x, points[k].y));
    ++counts[cell[k]];
  }
  std::vector<std::uint64_t> at(counts.size() + 1, 0);
  for (std::size_t c = 0; c < counts.size(); ++c) at[c + 1] = at[c] + counts[c];
  std::vector<std::size_t> to(n);
  for (std::size_t k = 0; k < n; ++k) to[k] = at[cell[k]]++;
  std::vector<Vec3> sorted(n);
  for (std::size_t k = 0; k < n; ++k) sorted[to[k]] = points[k];
  write_tile_points(out_path, key.col, key.row, kTileCells, counts, sorted);
  if (geographic) {
    const std::vector<Vec3> original = read_part(lonlat_path(part_path));
    for (std::size_t k = 0; k < n; ++k) sorted[to[k]] = original[k];
    write_tile_originals(tile_originals_path(out_path), sorted);
  }
}

// Whether p lies inside the convex polygon `hull` (counter-clockwise) or on it.
bool inside_hull(const Vec3& p, const std::vector<Vec3>& hull) {
  for (std::size_t k = 0; k < hull.size(); ++k)
    if (orient2d(hull[k], hull[(k + 1) % hull.size()], p) < 0) return false;
  return hull.size() >= 3;
}

// A 2D line's points get their heights on the TIN of every point, as `run` drapes them: each point's
// neighbourhood of cells is triangulated, grown until the triangle it falls in is final (pipeline/tiles.h).
void drape_lines(Constraints& c, const TileJob& job, DuplicatePolicy duplicates, const StageHooks& hooks) {
  std::map<std::pair<std::int64_t, std::int64_t>, std::vector<Vec3*>> by_cell;  // (gx, gy)
  const TileGrid grid(job.tile_size);
  for (auto* lines : {&c.breaklines, &c.boundary})
    for (ConstraintLine& l : *lines) {
      if (l.has_z) continue;
      for (std::size_t i = 0; i < l.points.size(); ++i) {
        Vec3& p = l.points[i];
        if (!inside_hull(p, job.hull))
          throw Error(l.where + ": point " + std::to_string(i + 1) +
                      " lies outside the points, so a 2D line has no height there (give it z, or keep it inside)");
        by_cell[{static_cast<std::int64_t>(std::floor(p.x / grid.cell)), static_cast<std::int64_t>(std::floor(p.y / grid.cell))}]
            .push_back(&p);
      }
    }
  if (by_cell.empty()) return;
  const ProgressFn bar = hooks.progress ? hooks.progress("Draping 2D lines") : ProgressFn{};
  PointSource src(job);
  std::size_t done = 0;
  for (const auto& [cell, points] : by_cell) {
    CellSet loaded;
    std::int64_t r = 1;
    loaded.add({cell.first - r, cell.second - r, cell.first + r + 1, cell.second + r + 1}, src.all());
    std::vector<Vec3> at;
    for (const Vec3* p : points) at.push_back(*p);
    for (;;) {
      std::vector<Vec3> pts;
      std::vector<std::uint64_t> ids;
      src.load(loaded, pts, ids);
      const bool everything = loaded.cells.size() >= static_cast<std::size_t>((src.all().x1 - src.all().x0) * (src.all().y1 - src.all().y0));
      std::vector<DrapeHit> hits = drape_points(std::move(pts), at, duplicates);
      CellSet more;
      bool settled = true;
      for (const DrapeHit& h : hits) {
        if (everything) break;
        if (!h.inside) {
          settled = false;
          break;
        }
        settled = is_final(h.corners[0], h.corners[1], h.corners[2], loaded, src, more) && settled;
      }
      if (settled) {
        for (std::size_t k = 0; k < points.size(); ++k) {
          if (!hits[k].inside) throw Error("tiles plan: cannot drape a 2D line point on the points");
          points[k]->z = hits[k].z;
        }
        break;
      }
      if (more.cells.empty()) {  // outside the loaded points' hull: a wider neighbourhood
        r *= 2;
        more.add({cell.first - r, cell.second - r, cell.first + r + 1, cell.second + r + 1}, src.all());
      }
      for (const auto& k : more.cells) loaded.cells.insert(k);
    }
    if (bar) bar(static_cast<double>(++done) / static_cast<double>(by_cell.size()));
  }
  if (hooks.step_done) hooks.step_done();
}

std::size_t line_points(const Constraints& c) {
  std::size_t n = 0;
  for (const auto* lines : {&c.breaklines, &c.boundary})
    for (const ConstraintLine& l : *lines) n += l.points.size();
  return n;
}

}  // namespace

std::size_t tile_memory_estimate(std::size_t points, double tile_size, double halo) {
  const double with_halo = static_cast<double>(points) * std::pow((tile_size + 2 * halo) / tile_size, 2);
  return static_cast<std::size_t>(with_halo * kTileBytesPerPoint) + kTileFixedBytes;
}

std::size_t merge_memory_estimate(std::size_t points, const GeometryFrame& frame, bool reprojected) {
  const bool moved = frame.geographic || frame.z_scale != 1 || reprojected;
  const std::size_t per_point = kMergeBytesPerPoint + (moved ? kMergeVertexCopyBytes : 0) + (frame.geographic ? kMergeVertexCopyBytes : 0);
  return points * per_point + kMergeFixedBytes;
}

TileJob plan_tiles(const TilePlanOptions& o, const StageHooks& hooks) {
  check_options(o);
  if (o.run.inputs.empty()) throw Error("no input files given");
  if (o.job_dir.empty()) throw Error("tiles plan: no job folder given (-o)");
  prepare_job_dir(o);
  const fs::path dir(o.job_dir), work = dir / ".plan";
  std::error_code ec;
  fs::create_directories(work, ec);
  if (ec) throw Error(work.string() + ": cannot create: " + ec.message());
  struct Cleanup {
    fs::path p;
    ~Cleanup() {
      std::error_code e;
      fs::remove_all(p, e);
    }
  } cleanup{work};
  // Ctrl-C or kill before the manifest is in place leaves no half job: the work folder and the tiles go.
  CleanupOnSignal work_on_signal(work.string(), true);
  auto tiles_on_signal = std::make_unique<CleanupOnSignal>((dir / "tiles").string(), true);
  // An error once tiles are written takes them along too: a failed plan leaves no part of a job.
  struct UnlessPlanned {
    fs::path dir;
    bool planned = false;
    ~UnlessPlanned() {
      std::error_code e;
      if (!planned) fs::remove_all(dir / "tiles", e), fs::remove(dir / "constraints.bin", e);
    }
  } unless_planned{dir};

  Spill s = spill_inputs(o, work / "points.bin", hooks);
  // The breaklines and boundaries in the frame; their points join the hull, as they join the TIN.
  PointsTin framed;
  framed.crs = s.crs;
  framed.frame = s.frame;
  Constraints constraints = read_constraints(o.run.constraints, std::move(s.outline), o.run.inputs.front(), framed, hooks);
  const std::vector<Vec3> points_hull = s.hull;
  if (!constraints.empty()) {
    std::vector<Vec3> both = s.hull;
    for (const auto* lines : {&constraints.breaklines, &constraints.boundary})
      for (const ConstraintLine& l : *lines) both.insert(both.end(), l.points.begin(), l.points.end());
    s.hull = convex_hull(std::move(both));
  }
  const double width = std::max(s.xmax - s.xmin, 0.0), height = std::max(s.ymax - s.ymin, 0.0);
  const double area = std::max(width * height, 1e-300);
  const double spacing = std::sqrt(area / static_cast<double>(s.points));
  const double halo0 = o.halo > 0 ? o.halo : 8 * spacing;

  // One tile's points with its halo, at the mean density, must fit the budget.
  double tile = o.tile_size;
  if (tile == 0) {
    const double fit = static_cast<double>(o.memory_budget / kTileBytesPerPoint);
    const double side = std::sqrt(fit * area / static_cast<double>(s.points)) - 2 * halo0;
    const double extent = std::max({width, height, spacing});
    tile = side >= extent ? nice_floor(extent) * 10 : nice_floor(std::max(side, 4 * halo0));
  }
  TileGrid grid(tile);
  const double cell = grid.cell;
  const double halo = std::ceil(halo0 / cell) * cell;

  const bool geographic = s.frame.geographic;
  const std::map<TileKey, std::size_t> counts = cut_spill(work / "points.bin", work, grid, hooks, s.points, geographic);
  fs::remove(work / "points.bin", ec);
  fs::remove(lonlat_path(work / "points.bin"), ec);

  TileJob job;
  job.dir = o.job_dir;
  job.tile_size = tile;
  job.halo = halo;
  job.seam_band = halo0 / 2;  // 4 mean spacings: the halo itself is rounded up to whole cells
  job.crs = s.crs;
  job.frame = s.frame;
  job.points = s.points;
  job.xmin = s.xmin, job.ymin = s.ymin, job.xmax = s.xmax, job.ymax = s.ymax, job.zmin = s.zmin, job.zmax = s.zmax;
  job.levels_spec = o.run.levels;
  if (job.levels_spec.fixed.empty() && job.levels_spec.interval == 0)
    job.levels_spec.interval = auto_contour_interval(s.zmin, s.zmax);
  job.levels = contour_levels(s.zmin, s.zmax, job.levels_spec);
  job.option_args = o.option_args;

  // Ids in row-major order of the tiles (std::map orders TileKey by row, then column).
  const ProgressFn bar = hooks.progress ? hooks.progress("Writing tiles") : ProgressFn{};
  json tiles = json::array();
  std::size_t most = 0;
  for (const auto& [key, n] : counts) {
    TileInfo t{static_cast<int>(job.tiles.size()), key.col, key.row, n};
    write_tile(work / part_name(key), (dir / "tiles" / (std::to_string(t.id) + ".bin")).string(), grid, key, n,
               geographic);
    fs::remove(work / part_name(key), ec);
    fs::remove(lonlat_path(work / part_name(key)), ec);
    job.tiles.push_back(t);
    most = std::max(most, n);
    tiles.push_back({{"id", t.id},
                     {"col", t.col},
                     {"row", t.row},
                     {"points", n},
                     {"file", "tiles/" + std::to_string(t.id) + ".bin"},
                     {"bounds", {grid.x0(key.col), grid.y0(key.row), grid.x0(key.col + 1), grid.y0(key.row + 1)}}});
    if (bar) bar(static_cast<double>(job.tiles.size()) / static_cast<double>(counts.size()));
  }
  if (hooks.step_done) hooks.step_done();
  if (!constraints.empty()) {
    job.hull = points_hull;  // draping: a 2D line point must lie within the points
    drape_lines(constraints, job, o.run.triangulate.duplicates, hooks);
    constraints.draped = true;
    // Arranged once: each tile inserts the pieces near it, their vertices numbered alike in every tile.
    // Indexed by cell, so that a tile reads only the pieces near it.
    const LineArrangement lines = arrange_lines(constraints, o.run.triangulate.max_edge);
    write_tile_constraints((dir / "constraints.bin").string(), lines,
                           index_line_cells(lines, job, TileGrid(job.tile_size), job_cells(job)));
    job.constraints = true;
    job.breakline_files = framed.breaklines;
    job.boundary_files = framed.boundary;
  }

  json m;
  m["format"] = "tinopt-tiles";
  m["version"] = 1;
  m["tinopt_version"] = TINOPT_VERSION;
  m["tile_size"] = tile;
  m["halo"] = halo;
  m["seam_band"] = job.seam_band;
  m["cells_per_tile"] = kTileCells;
  m["grid_origin"] = {0.0, 0.0};
  m["crs"] = s.crs;
  m["crs_name"] = crs_name(s.crs);
  m["frame"] = frame_json(s.frame);
  m["points"] = s.points;
  m["bounds"] = {s.xmin, s.ymin, s.xmax, s.ymax};
  m["z_range"] = {s.zmin, s.zmax};
  m["mean_spacing"] = spacing;
  m["memory_budget_bytes"] = o.memory_budget;
  m["memory_per_tile_bytes"] = tile_memory_estimate(most, tile, halo);  // the fullest tile
  m["memory_merge_bytes"] = merge_memory_estimate(s.points, s.frame, !o.run.t_srs.empty());
  m["contours"] = {{"interval", job.levels_spec.interval > 0 ? json(job.levels_spec.interval) : json()},
                   {"offset", job.levels_spec.offset},
                   {"fixed", job.levels_spec.fixed},
                   {"levels", job.levels}};
  m["options"] = o.option_args;
  m["command_line"] = o.run.command_line;
  m["inputs"] = o.run.inputs;
  m["read"] = s.files;
  m["tiles"] = tiles;
  if (!constraints.empty())
    m["constraints"] = {{"file", "constraints.bin"},
                        {"breaklines", constraints.breaklines.size()},
                        {"rings", constraints.boundary.size()},
                        {"line_points", line_points(constraints)},
                        {"breakline_files", constraint_files_json(framed.breaklines)},
                        {"boundary_files", constraint_files_json(framed.boundary)}};
  json hull = json::array();
  for (const Vec3& v : s.hull) hull.push_back({v.x, v.y});
  m["hull"] = hull;
  job.hull = s.hull;
  job.read = s.files;
  job.manifest = m;
  tiles_on_signal.reset();  // the tiles are complete; the manifest makes them a job
  AtomicFile file((dir / "manifest.json").string(), true);
  {
    std::ofstream out(file.temp_path(), std::ios::binary);
    out << m.dump(1) << "\n";
    if (!out.flush()) throw Error(file.path() + ": cannot write");
  }
  file.commit();
  unless_planned.planned = true;
  return job;
}

TileJob read_tile_job(const std::string& job_dir) {
  const std::string path = (fs::path(job_dir) / "manifest.json").string();
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path + ": cannot open (not a tiles job? run `tinopt tiles plan` first)");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return parse_tile_job(text, job_dir);
}

TileJob parse_tile_job(const std::string& text, const std::string& job_dir) {
  const std::string path = (fs::path(job_dir) / "manifest.json").string();
  json m;
  try {
    m = json::parse(text);
  } catch (const json::exception& e) {
    throw Error(path + ": not valid JSON: " + e.what());
  }
  if (!m.is_object() || !m.contains("format") || !m["format"].is_string() || m["format"] != "tinopt-tiles")
    throw Error(path + ": not a tinopt tiles manifest");
  if (!m.contains("version") || m["version"] != 1)
    throw Error(path + ": manifest version " + (m.contains("version") ? m["version"].dump() : "none") + " (this tinopt reads 1)");
  TileJob job;
  try {
    job.dir = job_dir;
    job.tile_size = m.at("tile_size").get<double>();
    job.halo = m.at("halo").get<double>();
    job.seam_band = m.at("seam_band").get<double>();
    if (json_integer<int>(m, "cells_per_tile", path) != kTileCells) throw Error(path + ": cells_per_tile differs from this tinopt's");
    job.crs = m.at("crs").get<std::string>();
    job.frame = frame_from_json(m.at("frame"), job.crs);
    job.points = json_integer<std::size_t>(m, "points", path);
    const auto b = m.at("bounds");
    job.xmin = b.at(0), job.ymin = b.at(1), job.xmax = b.at(2), job.ymax = b.at(3);
    job.zmin = m.at("z_range").at(0), job.zmax = m.at("z_range").at(1);
    const json& c = m.at("contours");
    job.levels_spec.interval = c.at("interval").is_null() ? 0.0 : c.at("interval").get<double>();
    job.levels_spec.offset = c.at("offset").get<double>();
    job.levels_spec.fixed = c.at("fixed").get<std::vector<double>>();
    job.levels = c.at("levels").get<std::vector<double>>();
    job.option_args = m.at("options").get<std::vector<std::string>>();
    job.read = m.at("read");
    for (const json& v : m.at("hull")) job.hull.push_back({v.at(0).get<double>(), v.at(1).get<double>(), 0});
    if (m.contains("constraints")) {
      const json& c = m.at("constraints");
      job.constraints = true;
      job.breakline_files = constraint_files_from_json(c.at("breakline_files"));
      job.boundary_files = constraint_files_from_json(c.at("boundary_files"));
    }
    for (const json& t : m.at("tiles")) {
      TileInfo info{json_integer<int>(t, "id", path), json_integer<std::int64_t>(t, "col", path),
                    json_integer<std::int64_t>(t, "row", path), json_integer<std::size_t>(t, "points", path)};
      if (info.id != static_cast<int>(job.tiles.size())) throw Error(path + ": tile ids are not 0, 1, 2, ...");
      job.tiles.push_back(info);
    }
  } catch (const json::exception& e) {
    throw Error(path + ": " + e.what());
  }
  if (!(job.tile_size > 0) || !std::isfinite(job.tile_size) || job.tiles.empty()) throw Error(path + ": no tiles");
  if (!(job.halo >= 0) || !std::isfinite(job.halo) || !(job.seam_band >= 0) || !std::isfinite(job.seam_band))
    throw Error(path + ": bad halo or seam band");
  job.manifest = std::move(m);
  return job;
}

int TileJob::tile_at(std::int64_t col, std::int64_t row) const {
  // The tiles are in row-major order: a binary search.
  const auto it = std::lower_bound(tiles.begin(), tiles.end(), std::pair{row, col}, [](const TileInfo& t, const auto& k) {
    return std::pair{t.row, t.col} < k;
  });
  return it != tiles.end() && it->row == row && it->col == col ? it->id : -1;
}

}  // namespace tinopt
