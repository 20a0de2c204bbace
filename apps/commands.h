// Each subcommand registers its options and its callback on the top-level CLI11 app.
#pragma once
#include <CLI/CLI.hpp>

namespace tinopt::cli {

void add_triangulate_command(CLI::App& app);
void add_stats_command(CLI::App& app);
void add_optimize_command(CLI::App& app);
void add_rasterize_command(CLI::App& app);
void add_contour_command(CLI::App& app);
void add_render_command(CLI::App& app);
// run records the whole command line in its report.
void add_run_command(CLI::App& app, int argc, char** argv);
// tiles: the group of the tiled-run subcommands; it calls the add_tiles_*_command of each.
void add_tiles_command(CLI::App& app);
void add_tiles_slurm_command(CLI::App* tiles);

}  // namespace tinopt::cli
