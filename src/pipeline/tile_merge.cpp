// tiles merge: the shares joined into one TIN pair, the contour pieces joined by topology, then the outputs of run.
#include <malloc.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <queue>
#include <set>

#include "contour/contour_pieces.h"
#include "core/energy.h"
#include "core/error.h"
#include "core/number_list.h"
#include "core/spill.h"
#include "io/tin_io.h"
#include "io/vector_writer.h"
#include "crs/crs.h"
#include "crs/frame.h"
#include "pipeline/json_integer.h"
#include "pipeline/run_outputs.h"
#include "pipeline/tile_files.h"
#include "pipeline/tile_grid.h"
#include "pipeline/tile_share.h"
#include "pipeline/tiles.h"

namespace tinopt {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

fs::path result_dir(const TileJob& job, int id) { return fs::path(job.dir) / "results" / std::to_string(id); }

json read_json(const fs::path& path) {
  std::ifstream in(path);
  if (!in) throw Error(path.string() + ": cannot open");
  try {
    return json::parse(in);
  } catch (const json::exception& e) {
    throw Error(path.string() + ": not valid JSON: " + e.what());
  }
}

PointReadReport read_report(const TileJob& job) {
  PointReadReport r;
  r.points = job.points;
  for (const json& f : job.read) {
    InputFileReport file;
    file.path = f.value("path", "");
    file.format = f.value("format", "");
    file.records = f.value("records", std::size_t{0});
    file.points = f.value("points", std::size_t{0});
    file.dropped = f.value("dropped", std::map<std::string, std::size_t>{});
    file.warnings = f.value("warnings", std::vector<std::string>{});
    r.files.push_back(std::move(file));
  }
  return r;
}

// Each breakline's chains from its edges {line, from, to}: joined where one edge ends at the next one's start,
// split where the line leaves the TIN. Lines in order; a line's chains from the one that starts it.
std::vector<std::vector<Index>> link_breaklines(std::vector<std::array<Index, 3>> edges, std::vector<std::size_t>& chain_lines) {
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  std::vector<std::vector<Index>> chains;
  for (std::size_t begin = 0; begin < edges.size();) {
    std::size_t end = begin;
    while (end < edges.size() && edges[end][0] == edges[begin][0]) ++end;
    std::map<Index, std::size_t> from;  // start vertex -> edge
    std::set<Index> ends;
    for (std::size_t k = begin; k < end; ++k) from.emplace(edges[k][1], k), ends.insert(edges[k][2]);
    std::vector<char> used(end - begin, 0);
    auto follow = [&](std::size_t k) {
      std::vector<Index> chain{edges[k][1]};
      while (!used[k - begin]) {
        used[k - begin] = 1;
        chain.push_back(edges[k][2]);
        const auto next = from.find(edges[k][2]);
        if (next == from.end()) break;
        k = next->second;
      }
      chains.push_back(std::move(chain));
      chain_lines.push_back(static_cast<std::size_t>(edges[begin][0]));
    };
    for (std::size_t k = begin; k < end; ++k)  // chain starts first, then closed lines
      if (!ends.count(edges[k][1])) follow(k);
    for (std::size_t k = begin; k < end; ++k)
      if (!used[k - begin]) follow(k);
    begin = end;
  }
  return chains;
}

// The TIN's boundary edges as sorted pairs of global ids, each pair sorted.
std::vector<std::array<std::uint64_t, 2>> boundary_edges(const Tin& tin, const std::vector<std::uint64_t>& ids) {
  std::vector<std::array<std::uint64_t, 2>> boundary;
  for (std::size_t t = 0; t < tin.triangles.size(); ++t)
    for (Index k = 0; k < 3; ++k)
      if (tin.neighbours[t][k] == kNone) {
        const std::uint64_t a = ids[tin.triangles[t][next3(k)]], b = ids[tin.triangles[t][prev3(k)]];
        boundary.push_back({std::min(a, b), std::max(a, b)});
      }
  std::sort(boundary.begin(), boundary.end());
  return boundary;
}

// A curve may stop only on the TIN's boundary (outline, lakes, voids). An end that matched nothing on an
// interior edge is a seam where a tile's pieces are missing or come from another run: the merged contours
// would break there, so nothing is written.
void check_loose_ends(const JoinReport& jr, const std::vector<std::array<std::uint64_t, 2>>& boundary, const TileJob& job,
                      const std::string& which) {
  if (jr.loose.empty()) return;
  std::size_t inside = 0;
  const LooseEnd* first = nullptr;
  for (const LooseEnd& l : jr.loose)
    if (!std::binary_search(boundary.begin(), boundary.end(), l.edge) && inside++ == 0) first = &l;
  if (inside == 0) return;
  const TileKey key = TileGrid(job.tile_size).tile_of(first->at.x, first->at.y);
  std::string tile;
  for (const TileInfo& t : job.tiles)
    if (t.col == key.col && t.row == key.row) tile = " in tile " + std::to_string(t.id);
  throw Error(job.dir + ": " + std::to_string(inside) + " ends of the " + which + " contours stop inside the TIN, the first at level " +
              format_number(first->level) + ", " + format_number(first->at.x) + " " + format_number(first->at.y) +
              (job.frame.geographic ? " (in the job's metric frame)" : "") + tile +
              ": the tiles' contour pieces do not fit together (missing, or from another run of a tile); nothing merged");
}

}  // namespace

std::vector<std::string> tile_states(const TileJob& job) {
  std::vector<std::string> states;
  for (const TileInfo& t : job.tiles) {
    const fs::path failed = fs::path(job.dir) / "results" / (std::to_string(t.id) + ".failed");
    std::error_code ec;
    if (fs::exists(failed, ec)) {
      std::ifstream in(failed);
      std::string why;
      std::getline(in, why);
      states.push_back("failed: " + why);
    } else if (fs::exists(result_dir(job, t.id) / "status.json", ec)) {
      states.push_back("done");
    } else {
      states.push_back("missing");
    }
  }
  return states;
}

RunResult merge_tiles(const TileJob& job, const RunOptions& o, const RunHooks& hooks) {
  const RunClock::time_point t0 = RunClock::now();
  (void)kTinFormats.at(o.tin_format);
  (void)kVectorFormats.at(o.contour_format);
  const std::vector<std::string> states = tile_states(job);
  std::string bad;
  std::size_t n_bad = 0;
  for (std::size_t k = 0; k < states.size(); ++k)
    if (states[k] != "done" && n_bad++ < 20) bad += (bad.empty() ? "" : "; ") + std::string("tile ") + std::to_string(k) + " " + states[k];
  if (n_bad > 0)
    throw Error(job.dir + ": " + std::to_string(n_bad) + " of " + std::to_string(states.size()) +
                " tiles not done, nothing merged: " + bad + (n_bad > 20 ? "; ..." : ""));
  warn_if_short(hooks, job.dir + ": the merge", "the plan's estimate, memory_merge_bytes",
                merge_memory_estimate(job.points, job.frame, !o.t_srs.empty()));
  const std::string target_crs = o.t_srs.empty() ? std::string() : crs_from_user_input(o.t_srs);
  OutputDir out(o.outdir, o.overwrite);
  RunStages stages(hooks);

  // The shares: vertices by global id (each share lists them sorted), triangles in tile order.
  ProgressFn bar = stages.begin("read", "Reading tiles");
  std::vector<TileShare> shares;
  std::vector<json> statuses;
  std::size_t distinct = 0;
  for (const TileInfo& t : job.tiles) {
    // The vertices now; each share's triangles once the vertices are joined and freed.
    shares.push_back(read_tile_share((result_dir(job, t.id) / "tin.bin").string(), ShareParts::Vertices));
    statuses.push_back(read_json(result_dir(job, t.id) / "status.json"));
    distinct += json_integer<std::size_t>(statuses.back(), "distinct_points", (result_dir(job, t.id) / "status.json").string());
    if (bar) bar(static_cast<double>(shares.size()) / static_cast<double>(job.tiles.size()));
  }
  stages.end();

  stages.begin("join", "Joining tiles");
  // Every vertex of every share in global id order: a merge of the shares' sorted lists, ties (a point two
  // tiles' triangles use) in tile order, so the merge keeps the same copy. A share's vertex then maps to its
  // merged index in one step.
  std::size_t n_uses = 0, n_delaunay = 0, n_optimized = 0, n_constrained = 0, n_breakline = 0;
  for (const TileShare& s : shares) {
    n_uses += s.ids.size();
    n_delaunay += s.counts.delaunay;
    n_optimized += s.counts.optimized;
    n_constrained += s.counts.constrained;
    n_breakline += s.counts.breakline_edges;
  }
  std::vector<std::uint64_t> ids;
  PointsTin points;
  Tin& del = points.triangulation.tin;
  ids.reserve(n_uses);  // the distinct points are a little fewer: the seams' are in several shares
  del.vertices.reserve(n_uses);
  if (job.frame.geographic) points.original.reserve(n_uses);
  std::vector<std::vector<Index>> merged(shares.size());  // per share: its vertices' merged indices
  for (std::size_t i = 0; i < shares.size(); ++i) merged[i].resize(shares[i].ids.size());
  {
    using Head = std::pair<std::uint64_t, std::uint32_t>;  // a share's next id, and the share
    std::priority_queue<Head, std::vector<Head>, std::greater<Head>> heads;
    std::vector<std::size_t> next(shares.size(), 0);
    for (std::size_t i = 0; i < shares.size(); ++i)
      if (!shares[i].ids.empty()) heads.push({shares[i].ids[0], static_cast<std::uint32_t>(i)});
    std::uint32_t last_share = 0;
    std::size_t last_k = 0;
    while (!heads.empty()) {
      const auto [id, share] = heads.top();
      heads.pop();
      const TileShare& s = shares[share];
      const std::size_t k = next[share]++;
      if (next[share] < s.ids.size()) heads.push({s.ids[next[share]], share});
      if (!ids.empty() && id == ids.back()) {
        if (!(s.vertices[k] == shares[last_share].vertices[last_k]))
          throw Error(job.dir + ": two tiles disagree on the coordinates of point " +
                      std::to_string(id & ((std::uint64_t{1} << kTileIdShift) - 1)) + " of tile " +
                      std::to_string(id >> kTileIdShift));
      } else {
        ids.push_back(id);
        del.vertices.push_back(s.vertices[k]);
        if (job.frame.geographic) points.original.push_back(s.original.empty() ? Vec3{} : s.original[k]);
      }
      merged[share][k] = static_cast<Index>(ids.size() - 1);
      last_share = share, last_k = k;
    }
  }
  std::vector<TileShare>().swap(shares);
  // The lines' vertices sort last (kConstraintTile): the data points come first.
  const std::size_t data_vertices = static_cast<std::size_t>(
      std::lower_bound(ids.begin(), ids.end(), kConstraintTile << kTileIdShift) - ids.begin());
  if (data_vertices != distinct)
    throw Error(job.dir + ": the tiles' triangles use " + std::to_string(data_vertices) + " of the " +
                std::to_string(distinct) + " distinct points: the tiles do not fit together");
  Tin optimized;
  std::vector<std::array<Index, 2>>& constrained = points.triangulation.constrained_edges;
  std::vector<std::array<Index, 3>> breakline_edges;
  del.triangles.reserve(n_delaunay);
  optimized.triangles.reserve(n_optimized);
  constrained.reserve(n_constrained);
  breakline_edges.reserve(n_breakline);
  for (std::size_t i = 0; i < job.tiles.size(); ++i) {
    const std::string path = (result_dir(job, job.tiles[i].id) / "tin.bin").string();
    const TileShare share = read_tile_share(path, ShareParts::Triangles);
    const std::vector<Index>& global = merged[i];
    if (share.counts.vertices != global.size()) throw Error(path + ": changed while the merge read it; nothing merged");
    for (const Triangle& t : share.delaunay) del.triangles.push_back({global[t[0]], global[t[1]], global[t[2]]});
    for (const Triangle& t : share.optimized) optimized.triangles.push_back({global[t[0]], global[t[1]], global[t[2]]});
    for (const auto& e : share.constrained)
      constrained.push_back({std::min(global[e[0]], global[e[1]]), std::max(global[e[0]], global[e[1]])});
    for (const auto& e : share.breakline_edges) breakline_edges.push_back({e[2], global[e[0]], global[e[1]]});
    std::vector<Index>().swap(merged[i]);
  }
  // An edge two tiles' triangles share came from both.
  std::sort(constrained.begin(), constrained.end());
  constrained.erase(std::unique(constrained.begin(), constrained.end()), constrained.end());
  points.triangulation.breakline_vertices = link_breaklines(std::move(breakline_edges), points.triangulation.breakline_chain_lines);
  malloc_trim(0);  // the shares' small blocks, before the neighbours take their place
  // From here on one TIN is in memory at a time, the other on disk: no stage needs both, and the pair with
  // its neighbours was the merge's peak (docs/scale.md). The optimised TIN comes in first for the seam pass.
  TinPair pair(del, optimized, true);
  // A triangle claimed twice, or two tiles triangulating a seam differently, shows here as a non-manifold edge.
  build_neighbours(pair.use(0), job.dir + ": merged Delaunay TIN");
  build_neighbours(pair.use(1), job.dir + ": merged optimised TIN");
  stages.end();

  // The seam pass: the band around the seams optimised with everything else locked.
  const TileGrid grid(job.tile_size);
  const VertexTest in_band = [&](const Vec3& p) { return in_seam_band(p, grid, job.seam_band); };
  OptimizeReport band_report;
  std::size_t band_triangles = 0;
  stages.begin("optimize", "");
  if (o.optimize.strategy != Strategy::None) {
    SubTin band = sub_tin(optimized, in_band);
    for (const Triangle& t : band.tin.triangles) band_triangles += in_seam_band(band.tin.vertices, t, grid, job.seam_band);
    if (band_triangles > 0) {
      OptimizeOptions oo = o.optimize;
      oo.locked_edges = locked_edges(band.tin, in_band);
      lock_in_sub(band, constrained, oo.locked_edges);
      band_report = optimize(band.tin, oo, hooks.on_level);
      put_back_into(optimized, band);  // with its neighbours
    }
  }
  stages.end();

  // Contour pieces joined by (level, edge).
  stages.begin("contour", "Joining contours");
  points.crs = job.crs;
  points.frame = job.frame;
  if (hooks.message && !points.frame.note.empty()) hooks.message(points.frame.note);
  if (hooks.message && !points.frame.units_note.empty()) hooks.message("note: " + points.frame.units_note);
  RunCurves curves;
  curves.spec = job.levels_spec;
  curves.levels = job.levels;
  json joins;
  // Both TINs have this outline: a swap changes interior edges only.
  const std::vector<std::array<std::uint64_t, 2>> boundary = boundary_edges(optimized, ids);
  for (const char* which : {"delaunay", "optimized"}) {
    std::vector<ContourPiece> pieces;
    if (std::string(which) == "optimized") {
      // The band's triangles changed after the tiles: their pieces come from here, the rest from the tiles.
      const PartTin band = part_tin(optimized.vertices, ids, optimized.triangles, [&](const Triangle& t) {
        return in_seam_band(optimized.vertices, t, grid, job.seam_band);
      });
      pieces = contour_pieces(band.tin, frame_levels(points.frame, job.levels), band.ids);
    }
    for (const TileInfo& t : job.tiles) {
      const fs::path p = result_dir(job, t.id) / (std::string(which) + ".pieces");
      std::ifstream in(p, std::ios::binary);
      if (!in) throw Error(p.string() + ": cannot open");
      std::vector<ContourPiece> part = read_pieces(in, p.string());
      pieces.insert(pieces.end(), std::make_move_iterator(part.begin()), std::make_move_iterator(part.end()));
    }
    JoinReport jr;
    std::vector<ContourLine> lines = join_pieces(std::move(pieces), &jr);
    check_loose_ends(jr, boundary, job, std::string(which) == "delaunay" ? "Delaunay" : "optimised");
    joins[which] = {{"pieces", jr.pieces}, {"joins", jr.joins}, {"loose_ends", jr.loose_ends}};
    FrameCurves fc = curves_in_frame(std::move(lines), points.frame, job.levels, o.simplify, target_crs);
    (std::string(which) == "delaunay" ? curves.delaunay : curves.optimized) = std::move(fc);
  }
  std::vector<std::uint64_t>().swap(ids);  // the pieces were its last use
  stages.end();

  // The report's input and optimiser sections, summed over the tiles.
  points.read = read_report(job);
  points.triangulation.input_points = job.points;
  TriangulateResult& tri = points.triangulation;
  if (job.constraints) {
    points.breaklines = job.breakline_files;
    points.boundary = job.boundary_files;
    for (const json& s : statuses) {
      const json& c = s.at("constraints");
      const std::string where = "status.json of tile " + s.value("tile", json()).dump();
      tri.constraint_vertices += json_integer<std::size_t>(c, "vertices_inserted", where);
      tri.draped_vertices += json_integer<std::size_t>(c, "vertices_draped", where);
      tri.constraint_on_points += json_integer<std::size_t>(c, "vertices_on_points", where);
      tri.points_outside += json_integer<std::size_t>(c, "points_outside_boundary", where);
      tri.intersection_vertices += json_integer<std::size_t>(c, "crossings", where);
      tri.split_vertices += json_integer<std::size_t>(c, "vertices_splitting_long_segments", where);
      tri.intersection_z_spread = std::max(tri.intersection_z_spread, c.at("crossing_z_spread").get<double>());
    }
  }
  for (const json& s : statuses) {
    const std::string where = "status.json of tile " + s.value("tile", json()).dump();
    tri.max_edge_removed += json_integer<std::size_t>(s.at("max_edge"), "removed", where);
    tri.max_edge_kept += json_integer<std::size_t>(s.at("max_edge"), "kept", where);
  }
  // Folded into another point: neither a vertex nor dropped outside the boundary.
  tri.duplicates_merged = job.points - data_vertices - tri.points_outside;
  OptimizeReport rep;
  rep.faces = optimized.triangles.size();
  rep.strategy = to_string(o.optimize.strategy);
  rep.energy = to_string(o.optimize.energy.kind);
  rep.schedule = to_string(o.optimize.schedule);
  rep.gamma = o.optimize.energy.gamma;
  rep.seed = o.optimize.seed;
  json tiles_json = json::array();
  std::vector<int> grown;
  double tile_seconds = 0;
  std::size_t peak = 0;
  rep.attempts = band_report.attempts, rep.swaps = band_report.swaps;
  rep.seconds = band_report.seconds;
  for (const json& s : statuses) {
    const std::string where = "status.json of tile " + s.value("tile", json()).dump();
    const int tile = json_integer<int>(s, "tile", where);
    rep.attempts += json_integer<std::size_t>(s.at("optimize"), "attempts", where);
    rep.swaps += json_integer<std::size_t>(s.at("optimize"), "swaps", where);
    rep.levels = std::max(rep.levels, json_integer<int>(s.at("optimize"), "levels", where));
    if (s.at("halo_grown").get<bool>()) grown.push_back(tile);
    const json timing = read_json(result_dir(job, tile) / "timings.json");
    tile_seconds += timing.at("seconds").at("total").get<double>();
    rep.seconds += timing.at("seconds").value("optimize", 0.0);
    peak = std::max(peak, json_integer<std::size_t>(timing, "peak_memory_bytes", "timings.json of tile " + std::to_string(tile)));
    tiles_json.push_back(s);
  }
  stages.begin("energies", "");
  // Table 1 holds F of the c and alpha energies at the chosen gamma, to the bit (the same terms, summed
  // exactly: core/energy.h); only the curvature energy needs a pass of its own.
  const auto chosen_f = [&](const Tin& tin, const EnergyTable& table) {
    const EnergyKind kind = o.optimize.energy.kind;
    return kind == EnergyKind::Cosine ? table.Fc : kind == EnergyKind::Angle ? table.Fa : total_energy(tin, o.optimize.energy);
  };
  rep.after = energy_table(pair.use(1), o.optimize.energy.gamma);
  rep.energy_after = chosen_f(optimized, rep.after);
  rep.before = energy_table(pair.use(0), o.optimize.energy.gamma);  // the TIN finish_run starts with
  rep.energy_before = chosen_f(del, rep.before);
  stages.end();
  json extra;
  extra["tiles"] = {{"job", job.dir},
                    {"count", job.tiles.size()},
                    {"tile_size", job.tile_size},
                    {"halo", job.halo},
                    {"halo_grown", grown},
                    {"seam_band", job.seam_band},
                    {"seam_pass", {{"triangles", band_triangles},
                                   {"attempts", band_report.attempts},
                                   {"swaps", band_report.swaps},
                                   {"seconds", band_report.seconds},
                                   {"F_before", band_report.energy_before},
                                   {"F_after", band_report.energy_after}}},
                    {"contour_joins", joins},
                    {"tile_seconds_sum", tile_seconds},
                    {"tile_peak_memory_bytes_max", peak},
                    {"status", tiles_json}};
  return finish_run(o, points, pair, rep, target_crs, out, stages, t0, &curves, extra);
}

}  // namespace tinopt
