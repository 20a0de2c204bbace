// Tiled runs (docs/scale.md): `tiles plan` cuts the points into tiles of a global grid, `tiles run` builds one
// tile's share of the TIN as an independent job, `tiles merge` joins the shares into the outputs of `run`.
//
// The rules that make tiling invisible:
// - Grid: tile (col, row) covers [col L, (col + 1) L) x [row L, (row + 1) L) in the geometry frame (the
//   points' CRS, or for lon/lat the metric frame of the first input; origin 0, so the same L gives the same
//   tiles in every job). Each tile file indexes its points by kTileCells^2 cells.
// - Final triangles: a tile triangulates its points plus those within the halo H. A triangle of that TIN is
//   the global Delaunay triangle when no point that was not loaded lies in its closed circumcircle (Isenburg
//   et al., streaming Delaunay). tiles run checks every triangle that meets the tile against the points of
//   the cells outside, and every boundary edge of its TIN that meets the tile against the hull of all points
//   (else the halo cut the TIN short there); where one fails it loads more cells and triangulates again.
//   CGAL breaks cocircular ties by symbolic perturbation in lexicographic order, so a grid's cells are split
//   the same way in every tile.
// - Ownership: a triangle belongs to the tile that holds its centroid (computed from sorted coordinates, so
//   both sides get the same bits), or, when no tile holds points there, to the tile of its first vertex
//   (smallest global id); when only lines made its corners, to the tile that holds the first corner a tile
//   holds, or to tile 0 when none does.
// - Constraints: the plan drapes the 2D lines and arranges all lines once (their vertices and crossings are
//   the same everywhere). A tile inserts the pieces near the cells it loaded and every ring near them whole
//   (tile 0 every ring where a triangle can have no corner in a tile); a triangle is final when no point or piece it left out could change it, and the
//   rings it left out put it inside or outside as a whole (tile_lines.h). Constrained edges stay locked.
// - --max-edge: the peeling order is geometric (triangulate/trim.h), so a cluster of long triangles (joined
//   by shared corners) peels the same in every TIN that holds it whole; a tile loads more cells until every
//   cluster that holds one of its triangles, and every triangle at the cluster's corners, is final.
// - Locking: the optimiser may swap only edges whose two triangles have all their corners inside the tile.
//   Every other edge (the seam band and the halo) keeps its Delaunay triangles, which the neighbour sees too.
// - Seam pass: once every tile is done, merge optimises the band within seam_band of every seam with the
//   rest locked; the triangles across a seam, which no tile could move, are optimised there.
// - Vertices are named by global ids (tile id << 40 | position in the tile file), contour pieces by the
//   edges (pairs of ids) they end on, so the merge joins them by topology (contour/contour_pieces.h).
#pragma once
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "crs/frame.h"
#include "pipeline/run_pipeline.h"

namespace tinopt {

inline constexpr int kTileCells = 16;  // cells per tile side in a tile file's index
inline constexpr std::size_t kTileBudgetBytes = std::size_t{2} << 30;  // default peak memory of one tiles run
// Peak memory of `tiles run` per point it loads (tile plus halo), the basis of the default tile size and of
// memory_per_tile_bytes: measured by bench/tiles_scale.sh (docs/scale.md). Plus the program's libraries.
inline constexpr std::size_t kTileBytesPerPoint = 300;
inline constexpr std::size_t kTileFixedBytes = std::size_t{64} << 20;
// Peak memory of `tiles merge` per point of the job (memory_merge_bytes). It holds one of the two TINs at a
// time, the other on disk (TinPair): measured 110 bytes a point at 20 M points (171 while it held both). A copy
// of the vertices in the output CRS adds 24 when that CRS moves them (lon/lat, a vertical unit, --t_srs), and
// lon/lat input 24 more (the points as read). The fixed part covers the libraries and the pictures' buffers.
inline constexpr std::size_t kMergeBytesPerPoint = 130, kMergeVertexCopyBytes = 24;
inline constexpr std::size_t kMergeFixedBytes = std::size_t{128} << 20;
// One tile's run, for a check on the points it loaded (warn_if_memory_short, pipeline/stages.h).
inline constexpr MemoryNeed kTileRunMemory{"tinopt tiles run", kTileBytesPerPoint, kTileFixedBytes,
                                           "free some, run it on a larger machine, or plan smaller tiles"};
// The estimates from those figures: a tile of `points` in its own file with its halo at the same density,
// and the merge of a job of `points`. `tiles run` and `tiles merge` warn when the memory available to them
// (core/memory_available.h) is smaller.
std::size_t tile_memory_estimate(std::size_t points, double tile_size, double halo);
// `reprojected`: the outputs go to another CRS (--t_srs).
std::size_t merge_memory_estimate(std::size_t points, const GeometryFrame& frame, bool reprojected);

struct TileInfo {
  int id = 0;
  std::int64_t col = 0, row = 0;
  std::size_t points = 0;  // in the tile's own file (not counting the halo)
};

// What manifest.json holds.
struct TileJob {
  std::string dir;
  double tile_size = 0;       // L
  double halo = 0;            // the first halo H of every tile (a multiple of the cell size L / kTileCells)
  double seam_band = 0;       // half-width of the band the merge optimises again: half the halo before rounding
  std::vector<TileInfo> tiles;
  std::string crs;            // WKT of the points
  GeometryFrame frame;        // where the tiles work: chosen by the first input (lon/lat: its UTM zone, frame.h)
  std::size_t points = 0;
  double xmin = 0, ymin = 0, xmax = 0, ymax = 0;  // in the frame
  double zmin = 0, zmax = 0;                      // as read: the contour levels are in the inputs' height unit
  std::vector<Vec3> hull;     // the convex hull of every point and line point (counter-clockwise; z unused)
  bool constraints = false;   // breaklines or boundary rings in dir/constraints.bin (pipeline/tile_files.h)
  std::vector<ConstraintFileReport> breakline_files, boundary_files;
  ContourLevels levels_spec;  // with the interval chosen
  std::vector<double> levels; // the global contour levels
  std::vector<std::string> option_args;  // the run options given to plan, as command-line words
  nlohmann::json read;        // what the readers reported (the "input" files of report.json)
  nlohmann::json manifest;    // the whole file

  int tile_at(std::int64_t col, std::int64_t row) const;  // its id, or -1 when the tile has no points
};

struct TilePlanOptions {
  RunOptions run;               // inputs, read options, contour levels; the rest is recorded for the tiles
  std::string job_dir;
  bool overwrite = false;       // replace an existing job in job_dir
  double tile_size = 0;         // 0: from the point density and memory_budget
  double halo = 0;              // 0: 8 mean point spacings (grown per tile where needed)
  std::size_t memory_budget = kTileBudgetBytes;
  std::vector<std::string> option_args;
};

// Reads every input once, one file at a time, and writes job_dir/manifest.json and job_dir/tiles/ID.bin.
// Breaklines and boundaries (and a single raster input's outline) go to job_dir/constraints.bin, in the frame,
// 2D lines draped on the TIN of every point, arranged once (triangulate/line_arrangement.h).
TileJob plan_tiles(const TilePlanOptions& options, const StageHooks& hooks = {});

// Reads job_dir/manifest.json. Throws Error naming the file when it is missing or not a tinopt tiles manifest.
TileJob read_tile_job(const std::string& job_dir);
// The same from the manifest's text (the fuzz target's entry); job_dir names the file in messages.
TileJob parse_tile_job(const std::string& text, const std::string& job_dir);

// One tile, as an independent job: job_dir/results/ID/ (tin.bin, delaunay.pieces, optimized.pieces,
// status.json, timings.json), replaced as a whole. On failure, job_dir/results/ID.failed says why and
// nothing else is left. `options` are the run options of the manifest.
nlohmann::json run_tile(const TileJob& job, int tile, const RunOptions& options, const RunHooks& hooks = {});

// Every tile's status: "done", "failed: why", or "missing".
std::vector<std::string> tile_states(const TileJob& job);

// Joins the tiles' results into the outputs of `run` in options.outdir. Throws Error naming the tiles
// that are missing or failed.
RunResult merge_tiles(const TileJob& job, const RunOptions& options, const RunHooks& hooks = {});

}  // namespace tinopt
