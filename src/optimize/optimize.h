// tinopt's optimiser: change only the connectivity of a TIN so that its edges follow the sharp
// features, by greedy descent (section 3.1) or simulated annealing (section 3.2) over edge swaps.
#pragma once
#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "core/energy.h"
#include "optimize/swap.h"
#include "core/tin.h"

namespace tinopt {

enum class Strategy { Anneal, Greedy, None, Randomize };
inline constexpr auto kStrategies = name_table<EnumName<Strategy>>(
    "strategy", {{Strategy::Anneal, "anneal", "simulated annealing"},
                 {Strategy::Greedy, "greedy", "greedy descent"},
                 {Strategy::None, "none"},
                 {Strategy::Randomize, "randomize"}});
static_assert(kStrategies.indexed());
constexpr const auto& names_of(Strategy) { return kStrategies; }

enum class Schedule { Paper, Adaptive };
inline constexpr auto kSchedules =
    name_table<EnumName<Schedule>>("schedule", {{Schedule::Paper, "paper"}, {Schedule::Adaptive, "adaptive"}});
static_assert(kSchedules.indexed());
constexpr const auto& names_of(Schedule) { return kSchedules; }

struct OptimizeOptions {
  Strategy strategy = Strategy::Anneal;
  EnergyParams energy;  // default F^c, gamma = 4
  SwapRules rules;      // default tau = 120 degrees, terrain rules on
  std::uint64_t seed = 1;
  Schedule schedule = Schedule::Adaptive;
  // 0 = the schedule's own default: paper 2 and 5 (the paper's values), adaptive 2 sweeps and the t0 factor
  // of chain_t0_factor (docs/optimizer.md).
  double t0_factor = 0;       // paper: T0 = -t0_factor * min dF; adaptive: a multiple of the calibrated T0 (all chains)
  int sweeps_per_level = 0;   // visits of every edge per temperature level
  double cooling = 0.9;       // paper: T <- 0.9 T
  int max_levels = 1000;      // safety cap; the report says when it was hit
  double rel_tol = 1e-4;      // adaptive: stop when F moved less than this (relative) over `calm_levels`
  int calm_levels = 3;
  std::size_t random_swaps = 0;      // Strategy::Randomize: how many random allowed swaps
  // Annealing of large TINs (50 k edges and more) in two halves on two threads. The result depends on
  // this setting, never on the machine or the timing: 1 anneals the whole TIN as one region.
  int threads = 2;
  // Annealing: independent runs ("chains") from the input with different random streams; the one with
  // the lowest F is kept. 0 = automatic: 4 up to 100 k triangles, fewer above, 1 above 200 k (whose start
  // a pilot chooses, optimize/pilot.h).
  int chains = 0;
  // Adaptive, automatic starts: the factor of a hot start. 0 = kHotStart for several chains, kPilotHotStart
  // for a single chain that its pilot started hot; the pilot gives its windows' chains the latter.
  double hot_factor = 0;
  std::vector<std::array<Index, 2>> locked_edges;  // vertex pairs never swapped (breaklines)
};

// One line of the annealing log (and of the progress display).
struct LevelLog {
  int level = 0;
  double temperature = 0;
  std::size_t attempts = 0, swaps = 0;
  double energy = 0;
};

// What a pilot may choose for a single chain (optimize/pilot.h): its start, or greedy descent instead.
enum class PilotStart { Cold, Hot, Greedy };
inline constexpr auto kPilotStarts = name_table<EnumName<PilotStart>>(
    "pilot start", {{PilotStart::Cold, "cold"}, {PilotStart::Hot, "hot"}, {PilotStart::Greedy, "greedy"}});
static_assert(kPilotStarts.indexed());
constexpr const auto& names_of(PilotStart) { return kPilotStarts; }

// What the pilot of a single chain found (optimize/pilot.h); windows = 0 when none ran.
struct PilotReport {
  int windows = 0, spread = 0;  // the roughest windows, and those spread along the TIN
  std::size_t triangles = 0;    // in all windows
  // F over the roughest windows at the end of the hot chain, of the cold chain, and of greedy descent;
  // over the spread windows, of the cold chain and of greedy
  double energy_hot = 0, energy_cold = 0, energy_greedy = 0;
  double energy_spread_cold = 0, energy_spread_greedy = 0;
  PilotStart start = PilotStart::Cold;  // what the whole TIN gets
  double seconds = 0;
};

struct OptimizeReport {
  std::size_t faces = 0;
  std::string strategy, energy, schedule;
  double gamma = 0, max_dihedral_deg = 0, min_thickness = 0;
  std::uint64_t seed = 0;
  int levels = 0;
  int regions = 1;
  int chains = 1, chain = 0;        // annealing chains run, and the one kept (lowest F)
  std::vector<double> chain_energy;  // F at the end of each chain
  PilotReport pilot;                 // how a single chain's start was chosen
  // Several automatic chains: greedy descent from the input competed, ended at this F, and was kept
  bool greedy_candidate = false, greedy_kept = false;
  double greedy_energy = 0;
  bool max_levels_hit = false;
  bool restored_input = false;  // annealing ended above the input's F and went back to the input
  std::size_t attempts = 0, swaps = 0;
  std::array<std::size_t, kRejectionKinds> rejected{};  // indexed by Rejection
  double seconds = 0;
  double seconds_setup = 0, seconds_search = 0, seconds_finish = 0;  // energies + reordering | swaps | back
  double t0 = 0;
  double t0_factor = 0, cooling = 0;
  int sweeps_per_level = 0;
  double energy_before = 0, energy_after = 0;  // the optimised functional
  EnergyTable before, after;                   // Table 1
  std::vector<LevelLog> log;
};

using LevelFn = std::function<void(const LevelLog&)>;

// The schedule parameters actually used (the zero "defaults" of OptimizeOptions resolved).
//
// How an annealing chain sets its first temperature. Adaptive schedule without a t0_factor of its own:
// with several chains they alternate a hot start (chain 0 and every even chain) and a cold one (odd
// chains), and the lowest F is kept; a single chain starts as the pilot decided (`pilot_hot`,
// optimize/pilot.h), or cold. Cold is the calibration of "Schedules" in docs/optimizer.md over every
// uphill swap; hot is kHotStart times it over the uphill swaps that are not rounding noise. Hot wins on
// dense data without points on the creases and on planar facets, cold where broad planar areas are
// sparsely sampled. A single chain's hot start is hotter (kPilotHotStart): it has no other chain to fall
// back on, and the pilot takes it only where it wins on the windows; on the large lidar roads it ends
// 7-10 % truer near the creases than kHotStart (docs/optimizer.md, "Large TINs"), while among several
// chains kHotStart keeps the dense roof exact, which a hotter start loses.
inline constexpr double kHotStart = 10, kPilotHotStart = 100, kColdStart = 1;
struct ChainStart {
  double t0_factor = kColdStart;
  bool hot = false;  // calibrate on the uphill swaps above the noise only
};
ChainStart chain_start(const OptimizeOptions& o, int chain, int chains, bool pilot_hot = false);
double effective_t0_factor(const OptimizeOptions& o);  // that of a single chain
int effective_sweeps_per_level(const OptimizeOptions& o);
int effective_chains(const OptimizeOptions& o, std::size_t triangles);
// The adaptive schedule with no start of the user's: its chains alternate hot and cold starts, a single
// chain's start is the pilot's, and greedy descent competes (small TINs) or is the pilot's third choice.
inline bool automatic_start(const OptimizeOptions& o) { return o.schedule == Schedule::Adaptive && o.t0_factor == 0; }

// Optimises tin in place. The vertex set, the boundary and (for terrain) upward orientation are kept.
OptimizeReport optimize(Tin& tin, const OptimizeOptions& options, const LevelFn& on_level = {});

// ---- building blocks, shared by the strategies (and tested one by one) ----

struct SwapCounters {
  std::size_t attempts = 0, swaps = 0;
  std::array<std::size_t, kRejectionKinds> rejected{};
  std::vector<double>* trace = nullptr;  // when set, the delta of every swap made, in order (tests)
  void count(const SwapEval& ev) {
    ++attempts;
    ++rejected[static_cast<int>(ev.rejection)];
  }
  void add(const SwapCounters& o) {
    attempts += o.attempts;
    swaps += o.swaps;
    for (int k = 0; k < kRejectionKinds; ++k) rejected[k] += o.rejected[k];
  }
};

// Greedy descent to a local minimum: always the best improving swap first (priority queue). With
// threads = 2 and a large TIN, the two halves of split_in_two (regions.h) descend in parallel, each
// best-first, and a last pass settles what they left: the result is still a local minimum.
void greedy(OptMesh& m, double tie_floor, SwapCounters& counters, int threads = 1);

// A floor under which energy changes are ties: a tiny fraction of the mean edge energy.
double tie_floor(const OptMesh& m);

}  // namespace tinopt
