// tiles run: one tile's share of the global TIN (the rules are in tiles.h).
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>

#include "contour/contour_pieces.h"
#include "core/error.h"
#include "core/predicates.h"
#include "crs/frame.h"
#include "io/atomic_file.h"
#include "io/output_dir.h"
#include "pipeline/contour_frame.h"
#include "pipeline/run_outputs.h"
#include "pipeline/tile_files.h"
#include "pipeline/tile_grid.h"
#include "pipeline/tile_share.h"
#include "pipeline/tiles.h"
#include "triangulate/trim.h"

namespace tinopt {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::int64_t floor_div(std::int64_t a, std::int64_t b) { return a / b - ((a % b != 0) && ((a < 0) != (b < 0))); }

// Global cells: cell (gx, gy) is cell (gx - 16 col, gy - 16 row) of tile (col, row).
struct CellBox {
  std::int64_t x0 = 0, y0 = 0, x1 = 0, y1 = 0;  // [x0, x1) x [y0, y1)
};

// The cells a tile has loaded: its own, its halo, and what the checks asked for (a strip along the hull,
// the cells of a point inside a circle). Ordered, so that the same cells load the same points in the same order.
struct CellSet {
  std::set<std::pair<std::int64_t, std::int64_t>> cells;  // (gy, gx)
  bool contains(std::int64_t gx, std::int64_t gy) const { return cells.count({gy, gx}) > 0; }
  void add(const CellBox& b, const CellBox& all) {
    for (std::int64_t gy = std::max(b.y0, all.y0); gy < std::min(b.y1, all.y1); ++gy)
      for (std::int64_t gx = std::max(b.x0, all.x0); gx < std::min(b.x1, all.x1); ++gx) cells.insert({gy, gx});
  }
};

class PointSource {
 public:
  PointSource(const TileJob& job) : job_(job), grid_(job.tile_size) {
    for (const TileInfo& t : job.tiles) {
      all_.x0 = std::min(all_.x0, t.col * kTileCells), all_.x1 = std::max(all_.x1, (t.col + 1) * kTileCells);
      all_.y0 = std::min(all_.y0, t.row * kTileCells), all_.y1 = std::max(all_.y1, (t.row + 1) * kTileCells);
    }
  }
  const TileGrid& grid() const { return grid_; }
  const CellBox& all() const { return all_; }
  std::string path(int id) const { return (fs::path(job_.dir) / "tiles" / (std::to_string(id) + ".bin")).string(); }

  const TilePointsHeader& header(int id) {
    auto it = headers_.find(id);
    if (it == headers_.end()) {
      TilePointsHeader h = read_tile_header(path(id));
      const TileInfo& t = job_.tiles[id];
      if (h.col != t.col || h.row != t.row || h.cells != kTileCells || h.offsets.back() != t.points)
        throw Error(path(id) + ": does not match the manifest's tile " + std::to_string(id));
      it = headers_.emplace(id, std::move(h)).first;
    }
    return it->second;
  }

  // Every point of the cells, runs of neighbouring cells of one tile row read at once, with its global id.
  void load(const CellSet& set, std::vector<Vec3>& points, std::vector<std::uint64_t>& ids) {
    for (auto it = set.cells.begin(); it != set.cells.end();) {
      const auto [gy, gx] = *it;
      const std::int64_t col = floor_div(gx, kTileCells), row = floor_div(gy, kTileCells);
      std::int64_t end = gx + 1;
      for (++it; it != set.cells.end() && it->first == gy && it->second == end && floor_div(end, kTileCells) == col; ++it)
        ++end;
      const int id = job_.tile_at(col, row);
      if (id < 0) continue;
      read_tile_cells(path(id), header(id), static_cast<int>(gx - col * kTileCells), static_cast<int>(gy - row * kTileCells),
                      static_cast<int>(end - col * kTileCells), static_cast<int>(gy - row * kTileCells) + 1,
                      std::uint64_t(id) << kTileIdShift, points, ids);
    }
  }

  // The points of one global cell (empty when no tile holds it), read once.
  const std::vector<Vec3>& cell(std::int64_t gx, std::int64_t gy) {
    const auto key = std::pair{gx, gy};
    auto it = cells_.find(key);
    if (it != cells_.end()) return it->second;
    std::vector<Vec3> pts;
    const std::int64_t col = floor_div(gx, kTileCells), row = floor_div(gy, kTileCells);
    const int id = job_.tile_at(col, row);
    if (id >= 0) {
      const TilePointsHeader& h = header(id);
      const std::size_t k = static_cast<std::size_t>((gy - row * kTileCells) * kTileCells + (gx - col * kTileCells));
      if (h.counts[k] > 0) {
        std::vector<std::uint64_t> ids;
        read_tile_cells(path(id), h, static_cast<int>(gx - col * kTileCells), static_cast<int>(gy - row * kTileCells),
                        static_cast<int>(gx - col * kTileCells) + 1, static_cast<int>(gy - row * kTileCells) + 1, 0,
                        pts, ids);
        ++cells_read_;
      }
    }
    return cells_.emplace(key, std::move(pts)).first->second;
  }
  std::size_t cells_read() const { return cells_read_; }

 private:
  const TileJob& job_;
  TileGrid grid_;
  CellBox all_{INT64_MAX, INT64_MAX, INT64_MIN, INT64_MIN};
  std::map<int, TilePointsHeader> headers_;
  std::map<std::pair<std::int64_t, std::int64_t>, std::vector<Vec3>> cells_;
  std::size_t cells_read_ = 0;
};

double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

// Whether the triangle (a, b, c) is final: no point of a cell outside `loaded` lies in its circumcircle or on it.
// When one does, the cells to load next go into `more`: that point's cell, and the circle's whole box when it
// is small, so that the next round settles the neighbourhood at once.
bool is_final(const Vec3& a, const Vec3& b, const Vec3& c, const CellSet& loaded, PointSource& src, CellSet& more) {
  const double bx = b.x - a.x, by = b.y - a.y, cx = c.x - a.x, cy = c.y - a.y;
  const double d = 2 * (bx * cy - by * cx);
  const double b2 = bx * bx + by * by, c2 = cx * cx + cy * cy;
  const double ux = a.x + (cy * b2 - by * c2) / d, uy = a.y + (bx * c2 - cx * b2) / d;
  const double r = std::hypot(ux - a.x, uy - a.y) * (1 + 1e-9) + 1e-300;
  const TileGrid& g = src.grid();
  const CellBox& all = src.all();
  // The cells the circle's box touches, within the job's cells (a degenerate circle: all of them).
  auto cell_of = [&](double v) {
    const double k = std::floor(v / g.cell);
    return static_cast<std::int64_t>(std::clamp(k, -9e15, 9e15));
  };
  CellBox box = all;
  if (std::isfinite(ux) && std::isfinite(uy) && std::isfinite(r))
    box = {std::max(cell_of(ux - r), all.x0), std::max(cell_of(uy - r), all.y0),
           std::min(cell_of(ux + r) + 1, all.x1), std::min(cell_of(uy + r) + 1, all.y1)};
  // The offending cell nearest the triangle: a big circle can hold many points far away, and loading the
  // nearest one first changes the triangle, so the next round asks again with a smaller circle.
  const double mx = (a.x + b.x + c.x) / 3, my = (a.y + b.y + c.y) / 3;
  double best = HUGE_VAL;
  CellBox nearest{};
  for (std::int64_t gy = box.y0; gy < box.y1; ++gy)
    for (std::int64_t gx = box.x0; gx < box.x1; ++gx) {
      if (loaded.contains(gx, gy)) continue;
      // The cell's rectangle against the circle first.
      const double x0 = static_cast<double>(gx) * g.cell, y0 = static_cast<double>(gy) * g.cell;
      const double dx = std::max({x0 - ux, 0.0, ux - (x0 + g.cell)}), dy = std::max({y0 - uy, 0.0, uy - (y0 + g.cell)});
      if (std::isfinite(r) && dx * dx + dy * dy > r * r) continue;
      const double dist = std::hypot(x0 + g.cell / 2 - mx, y0 + g.cell / 2 - my);
      if (dist >= best) continue;
      for (const Vec3& p : src.cell(gx, gy))
        if (incircle(a, b, c, p) >= 0) {
          best = dist;
          nearest = {gx, gy, gx + 1, gy + 1};
          break;
        }
    }
  if (best == HUGE_VAL) return true;
  more.add(nearest, all);
  if ((box.x1 - box.x0) * (box.y1 - box.y0) <= 64) more.add(box, all);
  return false;
}

// The cells within `halo` cells of the hull edge h0 -> h1, where it passes within `reach` of the point c.
void add_hull_strip(const Vec3& h0, const Vec3& h1, const Vec3& c, double reach, std::int64_t halo, PointSource& src,
                    CellSet& more) {
  const TileGrid& g = src.grid();
  const double len = std::hypot(h1.x - h0.x, h1.y - h0.y);
  const int steps = static_cast<int>(std::min(1e7, std::ceil(2 * len / g.cell))) + 1;
  for (int k = 0; k <= steps; ++k) {
    const double f = static_cast<double>(k) / steps;
    const double x = h0.x + f * (h1.x - h0.x), y = h0.y + f * (h1.y - h0.y);
    if (std::hypot(x - c.x, y - c.y) > reach) continue;
    const auto gx = static_cast<std::int64_t>(std::floor(x / g.cell)), gy = static_cast<std::int64_t>(std::floor(y / g.cell));
    more.add({gx - halo, gy - halo, gx + halo + 1, gy + halo + 1}, src.all());
  }
}

// Whether the boundary edge p -> q (the TIN on its left) has every point of the job on its left or on it.
bool on_global_hull(const Vec3& p, const Vec3& q, const std::vector<Vec3>& hull) {
  for (const Vec3& h : hull)
    if (orient2d(p, q, h) < 0) return false;
  return true;
}

struct Loaded {
  std::vector<Vec3> points;
  std::vector<std::uint64_t> ids;
};

json run_tile_checked(const TileJob& job, int id, const RunOptions& o, const RunHooks& hooks) {
  const auto t_start = std::chrono::steady_clock::now();
  json timings = json::object();
  const TileInfo& tile = job.tiles.at(static_cast<std::size_t>(id));
  PointSource src(job);
  const TileGrid& g = src.grid();
  const TileBox core = tile_box(g, tile);
  const CellBox core_cells{tile.col * kTileCells, tile.row * kTileCells, (tile.col + 1) * kTileCells,
                           (tile.row + 1) * kTileCells};

  const std::int64_t halo_cells = static_cast<std::int64_t>(std::llround(job.halo / g.cell));
  CellSet loaded;
  loaded.add({core_cells.x0 - halo_cells, core_cells.y0 - halo_cells, core_cells.x1 + halo_cells,
              core_cells.y1 + halo_cells},
             src.all());
  const std::size_t first_cells = loaded.cells.size();
  const auto all_cells = static_cast<std::size_t>((src.all().x1 - src.all().x0) * (src.all().y1 - src.all().y0));
  const Vec3 centre{(core.x0 + core.x1) / 2, (core.y0 + core.y1) / 2, 0};
  double hull_reach = job.tile_size + 2 * job.halo;  // how far along the hull a strip is loaded; doubles per round
  TriangulateResult tr;
  const GeometryFrame& frame = job.frame;  // the tile files are in it already
  std::vector<std::uint64_t> vid;  // global id of each TIN vertex
  std::size_t loaded_points = 0, checked = 0, rounds = 0;
  for (;;) {
    ++rounds;
    const auto t = std::chrono::steady_clock::now();
    Loaded in;
    src.load(loaded, in.points, in.ids);
    loaded_points = in.points.size();
    const bool everything = loaded.cells.size() >= all_cells;
    try {
      // The convex hull first: the checks below compare the TIN's boundary with the hull of all points.
      TriangulateOptions hull = o.triangulate;
      hull.sliver_ratio = 0;
      tr = triangulate(in.points, hull);
    } catch (const Error& e) {
      // Too few or collinear points around an outlier: a wider neighbourhood, until there is nothing more.
      if (!everything) {
        const std::int64_t grow = static_cast<std::int64_t>(1) << std::min<std::size_t>(rounds + 2, 40);
        loaded.add({core_cells.x0 - grow * halo_cells - grow, core_cells.y0 - grow * halo_cells - grow,
                    core_cells.x1 + grow * halo_cells + grow, core_cells.y1 + grow * halo_cells + grow},
                   src.all());
        continue;
      }
      throw Error("tile " + std::to_string(id) + " (" + std::to_string(loaded_points) + " points with its halo): " +
                  e.what());
    }
    vid.assign(tr.tin.vertices.size(), kNoGlobalId);
    for (std::size_t i = 0; i < in.ids.size(); ++i) {
      const Index v = tr.vertex_of_input.empty() ? static_cast<Index>(i) : tr.vertex_of_input[i];
      if (v >= 0 && vid[v] == kNoGlobalId) vid[v] = in.ids[i];
    }
    timings["triangulate"] = timings.value("triangulate", 0.0) + seconds_since(t);

    // Every triangle that meets the tile must be final, and the TIN must not end inside the tile short of
    // the hull of all points; otherwise more cells are loaded.
    const auto t2 = std::chrono::steady_clock::now();
    CellSet more;
    checked = 0;
    if (!everything) {
      const Tin& tin = tr.tin;
      auto meets_core = [&](const Vec3& a, const Vec3& b, const Vec3& c) {
        return std::max({a.x, b.x, c.x}) >= core.x0 && std::min({a.x, b.x, c.x}) <= core.x1 &&
               std::max({a.y, b.y, c.y}) >= core.y0 && std::min({a.y, b.y, c.y}) <= core.y1;
      };
      for (std::size_t k = 0; k < tin.triangles.size(); ++k) {
        const Vec3 &a = tin.vertices[tin.triangles[k][0]], &b = tin.vertices[tin.triangles[k][1]],
                   &c = tin.vertices[tin.triangles[k][2]];
        if (!meets_core(a, b, c)) continue;
        ++checked;
        is_final(a, b, c, loaded, src, more);
        for (int e = 0; e < 3; ++e) {
          if (tin.neighbours[k][e] != kNone) continue;
          const Vec3 &p = tin.vertices[tin.triangles[k][next3(e)]], &q = tin.vertices[tin.triangles[k][prev3(e)]];
          if (!meets_core(p, q, q) || on_global_hull(p, q, job.hull)) continue;
          // The halo cut the TIN short of the hull: load a strip along the hull edges near this one.
          for (std::size_t h = 0; h < job.hull.size(); ++h) {
            const Vec3 &h0 = job.hull[h], &h1 = job.hull[(h + 1) % job.hull.size()];
            const double m = job.halo;
            if (std::max(h0.x, h1.x) + m < std::min(p.x, q.x) || std::min(h0.x, h1.x) - m > std::max(p.x, q.x) ||
                std::max(h0.y, h1.y) + m < std::min(p.y, q.y) || std::min(h0.y, h1.y) - m > std::max(p.y, q.y))
              continue;
            add_hull_strip(h0, h1, centre, hull_reach, halo_cells, src, more);
          }
        }
      }
    }
    timings["final_check"] = timings.value("final_check", 0.0) + seconds_since(t2);
    std::size_t added = 0;
    for (const auto& cell : more.cells) added += loaded.cells.insert(cell).second;
    if (more.cells.empty()) break;
    hull_reach *= 2;
    if (rounds >= 64) loaded.add(src.all(), src.all());  // never loop for ever: all points are final
    if (hooks.message)
      hooks.message("tile " + std::to_string(id) + ": " + std::to_string(added) +
                    " more cells loaded (triangles reaching beyond the halo)");
  }

  // Hull slivers go as in `run`: peeling starts at the TIN's boundary, which meets the tile only on the hull
  // of all points (checked above); where the halo cut the TIN, the peeling stays in the halo.
  if (o.triangulate.sliver_ratio > 0) trim_hull_slivers(tr.tin, o.triangulate.sliver_ratio);
  const std::vector<char> owned = owned_triangles(job, g, tr.tin, vid, id);

  // The optimiser may move only what lies wholly inside the tile. It gets the triangles with a corner in the
  // tile, not the halo: its stopping rule compares F's changes with F, which the locked halo would dilute.
  const auto t3 = std::chrono::steady_clock::now();
  const VertexTest in_tile = [&](const Vec3& p) { return inside_tile(p, core); };
  SubTin sub = sub_tin(tr.tin, in_tile);
  OptimizeOptions oo = o.optimize;
  oo.locked_edges = locked_edges(sub.tin, in_tile);
  const OptimizeReport rep = optimize(sub.tin, oo, hooks.on_level);
  Tin optimized = put_back(tr.tin, sub);
  timings["optimize"] = seconds_since(t3);
  const std::vector<char> owned_opt = owned_triangles(job, g, optimized, vid, id);

  // The share: owned triangles of both TINs, their vertices (in the frame), their contour pieces.
  const auto t4 = std::chrono::steady_clock::now();
  TileShare share = make_share(tr.tin, owned, optimized, owned_opt, vid);
  if (frame.geographic) {
    // The lon/lat as read, from each point's own tile: the outputs give them back bit for bit.
    share.original.resize(share.ids.size());
    std::map<int, std::vector<std::size_t>> by_tile;
    for (std::size_t k = 0; k < share.ids.size(); ++k) by_tile[static_cast<int>(share.ids[k] >> kTileIdShift)].push_back(k);
    for (const auto& [t, ks] : by_tile) {
      std::vector<std::uint64_t> positions;
      for (std::size_t k : ks) positions.push_back(share.ids[k] & ((std::uint64_t{1} << kTileIdShift) - 1));
      const std::vector<Vec3> orig = read_tile_originals(tile_originals_path(src.path(t)), positions);
      for (std::size_t i = 0; i < ks.size(); ++i) share.original[ks[i]] = orig[i];
    }
  }
  const std::vector<double> levels = frame_levels(frame, job.levels);
  auto pieces = [&](const std::vector<Triangle>& triangles, const std::function<bool(const Triangle&)>& keep) {
    const PartTin part = part_tin(share.vertices, share.ids, triangles, keep);
    return contour_pieces(part.tin, levels, part.ids);
  };
  const std::vector<ContourPiece> del_pieces = pieces(share.delaunay, [](const Triangle&) { return true; });
  // The seam pass of the merge redoes the triangles with every corner in the band: their pieces come from it.
  const std::vector<ContourPiece> opt_pieces = pieces(
      share.optimized, [&](const Triangle& t) { return !in_seam_band(share.vertices, t, g, job.seam_band); });
  timings["contour"] = seconds_since(t4);

  std::size_t distinct = 0;
  for (std::uint64_t v : vid) distinct += (v >> kTileIdShift) == static_cast<std::uint64_t>(id);
  json status = {{"tile", id},
                 {"col", tile.col},
                 {"row", tile.row},
                 {"state", "done"},
                 {"halo", job.halo},
                 {"halo_grown", rounds > 1},
                 {"cells_loaded", loaded.cells.size()},
                 {"cells_added", loaded.cells.size() - first_cells},
                 {"points_loaded", loaded_points},
                 {"points", tile.points},
                 {"distinct_points", distinct},
                 {"tin_triangles", tr.tin.triangles.size()},
                 {"owned_triangles", {{"delaunay", share.delaunay.size()}, {"optimized", share.optimized.size()}}},
                 {"locked_edges", oo.locked_edges.size()},
                 {"final_checks", {{"triangles", checked}, {"cells_read", src.cells_read()}, {"rounds", rounds}}},
                 {"contour_pieces", {{"delaunay", del_pieces.size()}, {"optimized", opt_pieces.size()}}},
                 {"optimize", {{"strategy", rep.strategy},
                               {"attempts", rep.attempts},
                               {"swaps", rep.swaps},
                               {"levels", rep.levels},
                               {"chains", rep.chains},
                               {"restored_input", rep.restored_input},
                               {"F_before", rep.energy_before},
                               {"F_after", rep.energy_after}}}};

  const fs::path dir = fs::path(job.dir) / "results";
  std::error_code ec;
  fs::create_directories(dir, ec);
  OutputDir out((dir / std::to_string(id)).string(), true);
  write_tile_share(out.staged("tin.bin"), share);
  for (const auto& [name, pieces] : {std::pair{"delaunay.pieces", &del_pieces}, std::pair{"optimized.pieces", &opt_pieces}}) {
    std::ofstream f(out.staged(name), std::ios::binary);
    write_pieces(f, *pieces);
    if (!f.flush()) throw Error(out.staged(name) + ": cannot write (disk full?)");
  }
  write_text(out.staged("status.json"), status.dump(1) + "\n");
  timings["total"] = seconds_since(t_start);
  timings["optimize_search"] = rep.seconds_search;
  write_text(out.staged("timings.json"),
             json{{"seconds", timings}, {"peak_memory_bytes", peak_memory_bytes()}}.dump(1) + "\n");
  out.commit();
  return status;
}

}  // namespace

json run_tile(const TileJob& job, int id, const RunOptions& o, const RunHooks& hooks) {
  if (id < 0 || static_cast<std::size_t>(id) >= job.tiles.size())
    throw Error("tile " + std::to_string(id) + ": the job has tiles 0 to " + std::to_string(job.tiles.size() - 1));
  const fs::path failed = fs::path(job.dir) / "results" / (std::to_string(id) + ".failed");
  std::error_code ec;
  fs::remove(failed, ec);
  try {
    return run_tile_checked(job, id, o, hooks);
  } catch (const std::exception& e) {
    // The marker that merge reports; a result folder left by an earlier run is no longer trusted.
    fs::create_directories(failed.parent_path(), ec);
    AtomicFile f(failed.string(), true);
    {
      std::ofstream out(f.temp_path());
      out << e.what() << "\n";
    }
    f.commit();
    throw;
  }
}

}  // namespace tinopt
