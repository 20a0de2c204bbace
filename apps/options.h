// Option groups shared by the subcommands: each is declared once and feeds triangulate / optimize /
// contour and run alike (PDAL's "a stage declares its options once").
#pragma once
#include <CLI/CLI.hpp>
#include <cmath>
#include <string>

#include "contour/contour.h"
#include "triangulate/delaunay.h"
#include "optimize/optimize.h"
#include "io/point_reader.h"
#include "io/vector_writer.h"

namespace tinopt::cli {

// Reading points (every reader) and merging duplicates.
struct PointArgs {
  std::string duplicates = "mean", columns, classes, returns = "all", crs, z_field, layer;
  bool keep_withheld = false, keep_noise = false;
  int band = 1, stride = 1;
};
void add_point_options(CLI::App* cmd, PointArgs& a);
PointReadOptions to_read_options(const PointArgs& a);
TriangulateOptions to_triangulate_options(const PointArgs& a);

// The optimiser.
struct OptimizeArgs {
  std::string strategy = "anneal", energy = "c", schedule = "adaptive";
  double gamma = 4, max_dihedral_deg = 120, min_thickness = SwapRules{}.min_thickness, t0_factor = 0, cooling = 0.9;
  int sweeps_per_level = 0, max_levels = 1000, threads = 2, chains = 0;
  std::size_t swaps = 1000;
  std::uint64_t seed = 1;
  bool general = false;
};
void add_optimize_options(CLI::App* cmd, OptimizeArgs& a, bool allow_general = true);
OptimizeOptions to_optimize_options(const OptimizeArgs& a);
// Shows each temperature level on one self-overwriting line when stderr is a terminal; empty otherwise.
LevelFn level_display(bool quiet);

// Contour levels and fields (gdal_contour's names).
struct ContourArgs {
  std::string levels, elev = "ELEV";
  double interval = NAN, offset = 0, simplify = 0;  // NAN: no -i
  int index_every = 0;
  bool three_d = false;
};
void add_contour_options(CLI::App* cmd, ContourArgs& a);
// require_levels: without -i or --levels it is an error (contour); otherwise interval 0 = automatic (run).
ContourLevels to_contour_levels(const ContourArgs& a, bool require_levels);
ContourWriteOptions to_contour_write_options(const ContourArgs& a);

}  // namespace tinopt::cli
