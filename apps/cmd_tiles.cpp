// tinopt tiles ...: the tiled-run command group. Each subcommand registers itself on the group.
#include "commands.h"

namespace tinopt::cli {

void add_tiles_command(CLI::App& app) {
  CLI::App* tiles =
      app.add_subcommand("tiles", "Tiled runs: plan, run one tile, merge; scheduled by GNU parallel or Slurm")
          ->require_subcommand(1);
  add_tiles_slurm_command(tiles);
}

}  // namespace tinopt::cli
