// Option groups shared by the subcommands: each is declared once and feeds triangulate / optimize /
// contour and run alike (PDAL's "a stage declares its options once"). The options bind to the library's
// option structs, so every default shown by --help is the library's; only names and units are converted.
#pragma once
#include <CLI/CLI.hpp>
#include <cmath>
#include <memory>
#include <numbers>
#include <string>

#include "contour/contour.h"
#include "triangulate/delaunay.h"
#include "optimize/optimize.h"
#include "io/point_reader.h"
#include "io/tin_io.h"
#include "io/vector_writer.h"
#include "pipeline/stages.h"
#include "pipeline/run_pipeline.h"

namespace tinopt::cli {

// The library's run defaults, for the options that no option struct of a stage holds.
inline const RunOptions kRunDefaults;

// Choices for CLI::IsMember and the "a | b | c" of the help, from a library name table.
template <class Table>
CLI::IsMember choices(const Table& table) {
  return CLI::IsMember(table.names());
}

// "Output TIN (.ply, ...; .gpkg ...: one polygon per triangle)" for triangulate and optimize -o.
std::string tin_output_help();

// Reading points (every reader) and merging duplicates.
struct PointArgs {
  PointReadOptions read;  // CRS, raster band and stride, LAS flags, vector field and layer: bound in place
  TriangulateOptions triangulate;
  std::string duplicates = to_string(triangulate.duplicates), returns = to_string(read.las.returns);
  std::string columns, classes;  // lists, parsed into read.text.columns and read.las.classes
  ConstraintFiles constraints;   // --breaklines, --boundary: bound in place
};
void add_point_options(CLI::App* cmd, PointArgs& a);
PointReadOptions to_read_options(const PointArgs& a);
TriangulateOptions to_triangulate_options(const PointArgs& a);

// The optimiser.
struct OptimizeArgs {
  OptimizeOptions options;  // the numbers are bound in place
  std::string strategy = to_string(options.strategy), energy = to_string(options.energy.kind),
              schedule = to_string(options.schedule);
  double max_dihedral_deg = options.rules.max_dihedral * 180 / std::numbers::pi;
  bool general = !options.rules.terrain;
  // The library's 0 swaps nothing; --strategy randomize without --swaps should do something visible.
  std::size_t swaps = 1000;
};
void add_optimize_options(CLI::App* cmd, OptimizeArgs& a, bool allow_general = true);
OptimizeOptions to_optimize_options(const OptimizeArgs& a);
// The terminal side of a stage's hooks: warnings always, notes and progress bars unless quiet. `bar` holds
// the bar of the running step; it must outlive the hooks.
StageHooks terminal_hooks(bool quiet, std::unique_ptr<TerminalProgress>& bar);

// Shows each temperature level on one self-overwriting line when stderr is a terminal; empty otherwise.
LevelFn level_display(bool quiet);

// Contour levels and fields (gdal_contour's names).
struct ContourArgs {
  ContourLevels spec;          // offset bound in place
  ContourWriteOptions write;   // field name, 3D, index contours bound in place
  std::string levels;
  // NAN: no -i given; the library's interval 0 would not tell "not given" from "-i 0".
  double interval = NAN;
  double simplify = kRunDefaults.simplify;
};
void add_contour_options(CLI::App* cmd, ContourArgs& a);
// require_levels: without -i or --levels it is an error (contour); otherwise interval 0 = automatic (run).
ContourLevels to_contour_levels(const ContourArgs& a, bool require_levels);
ContourWriteOptions to_contour_write_options(const ContourArgs& a);

// Everything `run` takes besides its inputs and output folder (tiles plan records the same set).
struct RunArgs {
  RunOptions run;  // inputs, output folder, CRS, formats, picture size, overwrite: bound in place
  PointArgs points;
  OptimizeArgs optimize;
  ContourArgs contours;
  bool no_html = false, quiet = false;
};
void add_run_options(CLI::App* cmd, RunArgs& a);
RunOptions to_run_options(const RunArgs& a);
// The lines run (and tiles merge) print on stderr when done; the report's path on stdout.
void print_run_summary(const RunResult& r, const std::string& outdir, bool levels_shown);

}  // namespace tinopt::cli
