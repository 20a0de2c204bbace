// Section 3.2: simulated annealing over edge swaps, with the paper's schedule or an adaptive one.
#pragma once
#include "optimize/optimize.h"
#include "core/rng.h"

namespace tinopt {

struct AnnealResult {
  int levels = 0;
  int regions = 1;  // 2: the TIN was split in two halves annealed on two threads, borders shifting per level
  bool max_levels_hit = false;
  double t0 = 0;
};

AnnealResult anneal(OptMesh& m, const OptimizeOptions& options, const ChainStart& start, double floor,
                    SwapCounters& counters,
                    std::vector<LevelLog>& log, const LevelFn& on_level);

// The first temperature: paper, -t0_factor * (most negative dF), 0 when no allowed swap lowers F;
// adaptive, from the median uphill dF, so that it does not grow with the number of edges.
double initial_temperature(const OptMesh& m, const OptimizeOptions& options, const ChainStart& start, double floor);

}  // namespace tinopt
