// tiles run: one tile's share of the global TIN (the rules are in tiles.h).
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <set>

#include "contour/contour_pieces.h"
#include "core/error.h"
#include "core/predicates.h"
#include "core/spill.h"
#include "crs/frame.h"
#include "io/atomic_file.h"
#include "io/output_dir.h"
#include "pipeline/contour_frame.h"
#include "pipeline/run_outputs.h"
#include "pipeline/tile_files.h"
#include "pipeline/tile_grid.h"
#include "pipeline/tile_share.h"
#include "pipeline/tile_source.h"
#include "pipeline/tiles.h"
#include "triangulate/trim.h"

namespace tinopt {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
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

std::uint64_t edge_key(Index a, Index b) {
  if (a > b) std::swap(a, b);
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(a)) << 32) | static_cast<std::uint32_t>(b);
}

// The share's constrained and breakline edges (those of owned Delaunay triangles), and what the lines did
// here, for report.json: a vertex of the lines counts in the tile whose box holds it (tile 0 where no tile is),
// and so does a point outside the boundary.
json share_constraints(const TriangulateResult& tr, const std::vector<char>& owned, const std::vector<std::uint64_t>& vid,
                       const LineArrangement& lines, const TileJob& job, const TileGrid& g, int id,
                       const std::vector<std::uint64_t>& input_ids, TileShare& share) {
  if (lines.empty()) return json();
  std::vector<std::pair<std::uint64_t, std::uint64_t>> owned_edges;
  for (std::size_t t = 0; t < tr.tin.triangles.size(); ++t)
    if (owned[t])
      for (Index i = 0; i < 3; ++i) {
        const std::uint64_t a = vid[tr.tin.triangles[t][i]], b = vid[tr.tin.triangles[t][next3(i)]];
        owned_edges.push_back({std::min(a, b), std::max(a, b)});
      }
  std::sort(owned_edges.begin(), owned_edges.end());
  auto is_owned = [&](Index a, Index b) {
    return std::binary_search(owned_edges.begin(), owned_edges.end(), std::pair{std::min(vid[a], vid[b]), std::max(vid[a], vid[b])});
  };
  auto local = [&](Index v) {
    return static_cast<Index>(std::lower_bound(share.ids.begin(), share.ids.end(), vid[v]) - share.ids.begin());
  };
  for (const auto& e : tr.constrained_edges)
    if (is_owned(e[0], e[1])) share.constrained.push_back({local(e[0]), local(e[1])});
  for (std::size_t c = 0; c < tr.breakline_vertices.size(); ++c) {
    const std::vector<Index>& chain = tr.breakline_vertices[c];
    for (std::size_t j = 0; j + 1 < chain.size(); ++j)
      if (is_owned(chain[j], chain[j + 1]))
        share.breakline_edges.push_back({local(chain[j]), local(chain[j + 1]), static_cast<Index>(tr.breakline_chain_lines[c])});
  }
  // Every vertex in the tile's box was inserted: the pieces at it meet the box.
  auto here = [&](Index v) {
    const TileKey k = g.tile_of(lines.vertices[v].x, lines.vertices[v].y);
    return std::max(job.tile_at(k.col, k.row), 0) == id;
  };
  std::size_t inserted = 0, draped = 0, on_points = 0, outside = 0, crossings = 0, splits = 0;
  double spread = 0;
  for (std::size_t v = 0; v < lines.vertices.size(); ++v) {
    if (!here(static_cast<Index>(v))) continue;
    const bool made = lines.made[v] && tr.line_vertex_added[v];  // its first line point, inserted (constrained.cpp)
    inserted += made, draped += made && lines.kind[v] == LineArrangement::kPoint2d;
    on_points += lines.points_at[v] - made;
    if (lines.kind[v] < LineArrangement::kSplit || !tr.line_vertex_added[v]) continue;
    if (lines.kind[v] == LineArrangement::kSplit) ++splits, ++inserted;
    else ++crossings, spread = std::max(spread, lines.z_spread[v]);
  }
  if (!tr.vertex_of_input.empty())
    for (std::size_t i = 0; i < input_ids.size(); ++i)
      outside += (input_ids[i] >> kTileIdShift) == static_cast<std::uint64_t>(id) && tr.vertex_of_input[i] == kNone;
  return {{"vertices_inserted", inserted},
          {"vertices_draped", draped},
          {"vertices_on_points", on_points},
          {"points_outside_boundary", outside},
          {"crossings", crossings},
          {"vertices_splitting_long_segments", splits},
          {"crossing_z_spread", spread},
          {"constrained_edges", share.constrained.size()}};
}

// The triangles --max-edge trimming must see final for the tile to trim as the whole TIN does: every cluster
// of long triangles (joined by a shared corner, which is all the peeling rule looks at) that holds one of
// `mine`, and every triangle at a corner of such a cluster (whether a corner is on the boundary).
std::vector<char> trim_zone(const Tin& tin, const std::vector<char>& is_long, const std::vector<char>& mine) {
  const std::size_t nt = tin.triangles.size(), nv = tin.vertices.size();
  std::vector<std::size_t> start(nv + 1, 0);  // every triangle at each vertex
  for (const Triangle& t : tin.triangles)
    for (Index v : t) ++start[static_cast<std::size_t>(v) + 1];
  for (std::size_t v = 0; v < nv; ++v) start[v + 1] += start[v];
  std::vector<Index> at(start.back());
  std::vector<std::size_t> fill(start.begin(), start.end() - 1);
  for (std::size_t t = 0; t < nt; ++t)
    for (Index v : tin.triangles[t]) at[fill[v]++] = static_cast<Index>(t);
  std::vector<char> zone(nt, 0), seen(nt, 0);
  std::vector<Index> stack;
  for (std::size_t t0 = 0; t0 < nt; ++t0) {
    if (!is_long[t0] || !mine[t0] || seen[t0]) continue;
    stack.push_back(static_cast<Index>(t0));
    seen[t0] = 1;
    while (!stack.empty()) {
      const Index t = stack.back();
      stack.pop_back();
      for (Index v : tin.triangles[t])
        for (std::size_t k = start[v]; k < start[v + 1]; ++k) {
          const Index u = at[k];
          zone[u] = 1;
          if (is_long[u] && !seen[u]) seen[u] = 1, stack.push_back(u);
        }
    }
  }
  return zone;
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
  std::optional<LineIndex> line_index;
  if (job.constraints) line_index.emplace((fs::path(job.dir) / "constraints.bin").string(), id);
  const LineArrangement no_lines;
  const LineArrangement* lines = &no_lines;  // the lines this round inserts
  std::vector<std::uint64_t> constrained_keys;  // of the TIN's constrained edges, sorted
  std::vector<std::uint64_t> input_ids;         // of the points triangulated, in their order
  std::size_t loaded_points = 0, checked = 0, rounds = 0;
  bool warned = false;
  for (;;) {
    ++rounds;
    const auto t = std::chrono::steady_clock::now();
    Loaded in;
    src.load(loaded, in.points, in.ids);
    loaded_points = in.points.size();
    // A halo grown across a void holds more points than the plan's estimate counted: once, say so.
    if (rounds > 1 && !warned)
      warned = warn_if_memory_short(hooks, job.dir + ": tile " + std::to_string(id) + " with its halo grown",
                                    loaded_points,
                                    in.points.capacity() * sizeof(Vec3) + in.ids.capacity() * sizeof(std::uint64_t),
                                    kTileRunMemory);
    const bool everything = loaded.cells.size() >= all_cells;
    try {
      // The convex hull first: the checks below compare the TIN's boundary with the hull of all points.
      TriangulateOptions hull = o.triangulate;
      hull.sliver_ratio = 0;
      hull.trim_long = false;  // once the clusters of long triangles are final, below
      if (line_index) lines = &line_index->choose(loaded);
      tr = triangulate(in.points, *lines, hull);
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
    for (std::size_t v = 0; v < tr.constraint_vertex_number.size(); ++v)
      if (tr.constraint_vertex_number[v] >= 0)
        vid[v] = kConstraintTile << kTileIdShift | static_cast<std::uint64_t>(tr.constraint_vertex_number[v]);
    input_ids = std::move(in.ids);
    constrained_keys.clear();
    for (const auto& e : tr.constrained_edges) constrained_keys.push_back(edge_key(e[0], e[1]));
    std::sort(constrained_keys.begin(), constrained_keys.end());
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
      // Those it owns too: the triangles only lines made where no tile holds points (tile_share.cpp).
      const bool trims = o.triangulate.max_edge > 0;
      const std::vector<char> owns = job.constraints || trims ? owned_triangles(job, g, tin, vid, id) : std::vector<char>{};
      const Blockers blockers(tin, tr.constrained_edges, g);
      std::vector<char> zone;
      if (trims) {
        std::vector<char> mine = owns;
        for (std::size_t k = 0; k < tin.triangles.size(); ++k)
          mine[k] = mine[k] || meets_core(tin.vertices[tin.triangles[k][0]], tin.vertices[tin.triangles[k][1]],
                                          tin.vertices[tin.triangles[k][2]]);
        zone = trim_zone(tin, long_triangles(tin, o.triangulate.max_edge, &tr.constrained_edges), mine);
      }
      for (std::size_t k = 0; k < tin.triangles.size(); ++k) {
        const Vec3 &a = tin.vertices[tin.triangles[k][0]], &b = tin.vertices[tin.triangles[k][1]],
                   &c = tin.vertices[tin.triangles[k][2]];
        const bool in_zone = !zone.empty() && zone[k];
        if (!meets_core(a, b, c) && (owns.empty() || !owns[k]) && !in_zone) continue;
        ++checked;
        is_final(a, b, c, loaded, src, more, blockers, line_index ? &*line_index : nullptr);
        for (int e = 0; e < 3; ++e) {
          if (tin.neighbours[k][e] != kNone) continue;
          // A ring's edge bounds the clipped TIN wherever it runs: only the others must lie on the hull.
          if (std::binary_search(constrained_keys.begin(), constrained_keys.end(),
                                 edge_key(tin.triangles[k][next3(e)], tin.triangles[k][prev3(e)])))
            continue;
          const Vec3 &p = tin.vertices[tin.triangles[k][next3(e)]], &q = tin.vertices[tin.triangles[k][prev3(e)]];
          if ((!meets_core(p, q, q) && !in_zone) || on_global_hull(p, q, job.hull)) continue;
          if (in_zone) {  // where a cluster reaches the halo's end: the cells beyond
            const auto gx = static_cast<std::int64_t>(std::floor(std::min(p.x, q.x) / g.cell)),
                       gy = static_cast<std::int64_t>(std::floor(std::min(p.y, q.y) / g.cell));
            const auto hx = static_cast<std::int64_t>(std::floor(std::max(p.x, q.x) / g.cell)),
                       hy = static_cast<std::int64_t>(std::floor(std::max(p.y, q.y) / g.cell));
            more.add({gx - halo_cells, gy - halo_cells, hx + halo_cells + 1, hy + halo_cells + 1}, src.all());
          }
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

  // --max-edge as in `run`, on clusters of long triangles that are final whenever they hold one of the tile's.
  std::size_t long_removed = 0, long_kept = 0;
  if (o.triangulate.max_edge > 0) {
    const std::vector<char> before = owned_triangles(job, g, tr.tin, vid, id);
    const std::vector<char> is_long = long_triangles(tr.tin, o.triangulate.max_edge, &tr.constrained_edges);
    std::vector<char> removed;
    trim_long_triangles(tr.tin, o.triangulate.max_edge, &tr.constrained_edges, &removed);
    for (std::size_t k = 0; k < before.size(); ++k)
      if (before[k] && is_long[k]) ++(removed[k] ? long_removed : long_kept);
  }
  // Hull slivers go as in `run`: peeling starts at the TIN's boundary, which meets the tile only on the hull
  // of all points (checked above); where the halo cut the TIN, the peeling stays in the halo.
  if (o.triangulate.sliver_ratio > 0) trim_hull_slivers(tr.tin, o.triangulate.sliver_ratio, &tr.constrained_edges);
  std::vector<char> owned = owned_triangles(job, g, tr.tin, vid, id);

  // The optimiser may move only what lies wholly inside the tile. It gets the triangles with a corner in the
  // tile, not the halo: its stopping rule compares F's changes with F, which the locked halo would dilute.
  const auto t3 = std::chrono::steady_clock::now();
  const VertexTest in_tile = [&](const Vec3& p) { return inside_tile(p, core); };
  SubTin sub = sub_tin(tr.tin, in_tile);
  OptimizeOptions oo = o.optimize;
  oo.locked_edges = locked_edges(sub.tin, in_tile);
  lock_in_sub(sub, tr.constrained_edges, oo.locked_edges);
  // The whole TIN waits on disk while the optimiser works on the tile's part of it (72 bytes a point).
  const std::size_t tin_triangles = tr.tin.triangles.size();
  ParkedTin parked(tr.tin, true);
  const OptimizeReport rep = optimize(sub.tin, oo, hooks.on_level);
  parked.put_back(tr.tin);
  Tin optimized = put_back(tr.tin, sub);
  sub = SubTin{};
  timings["optimize"] = seconds_since(t3);
  std::vector<char> owned_opt = owned_triangles(job, g, optimized, vid, id);

  // The share: owned triangles of both TINs, their vertices (in the frame), their contour pieces.
  const auto t4 = std::chrono::steady_clock::now();
  TileShare share = make_share(tr.tin, owned, optimized, owned_opt, vid);
  const json line_counts = share_constraints(tr, owned, vid, *lines, job, g, id, input_ids, share);
  std::size_t distinct = 0;
  for (std::uint64_t v : vid) distinct += (v >> kTileIdShift) == static_cast<std::uint64_t>(id);
  // From here on only the share is needed: both whole TINs go before the contour pieces are made.
  tr = TriangulateResult{};
  optimized = Tin{};
  std::vector<std::uint64_t>().swap(vid);
  std::vector<std::uint64_t>().swap(input_ids);
  std::vector<char>().swap(owned);
  std::vector<char>().swap(owned_opt);
  if (frame.geographic) {
    // The lon/lat as read, from each point's own tile: the outputs give them back bit for bit.
    share.original.resize(share.ids.size());
    std::map<int, std::vector<std::size_t>> by_tile;
    for (std::size_t k = 0; k < share.ids.size(); ++k) {
      if ((share.ids[k] >> kTileIdShift) != kConstraintTile) {
        by_tile[static_cast<int>(share.ids[k] >> kTileIdShift)].push_back(k);
        continue;
      }
      // A vertex the lines made goes back as in `run` (crs/frame.h restore_exact): through the frame.
      std::vector<Vec3> p{share.vertices[k]};
      from_metric(frame.metric, p);
      share.original[k] = p[0];
    }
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
                 {"tin_triangles", tin_triangles},
                 {"owned_triangles", {{"delaunay", share.delaunay.size()}, {"optimized", share.optimized.size()}}},
                 {"locked_edges", oo.locked_edges.size()},
                 {"constraints", line_counts},
                 {"line_pieces", {{"inserted", lines->pieces.size()},
                                  {"read", line_index ? line_index->pieces_read() : 0},
                                  {"of", line_index ? line_index->pieces_in_job() : 0}}},
                 {"max_edge", {{"removed", long_removed}, {"kept", long_kept}}},
                 {"final_checks", {{"triangles", checked}, {"cells_read", src.cells_read()}, {"rounds", rounds}}},
                 {"contour_pieces", {{"delaunay", del_pieces.size()}, {"optimized", opt_pieces.size()}}},
                 {"optimize", {{"strategy", rep.strategy},
                               {"attempts", rep.attempts},
                               {"swaps", rep.swaps},
                               {"levels", rep.levels},
                               {"chains", rep.chains},
                               {"pilot_start", rep.pilot.windows == 0 ? "none" : to_string(rep.pilot.start)},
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
  const TileInfo& t = job.tiles[static_cast<std::size_t>(id)];
  warn_if_short(hooks, job.dir + ": tile " + std::to_string(id), "the plan's estimate for its points",
                tile_memory_estimate(t.points, job.tile_size, job.halo), kTileRunMemory.remedy);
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
