// The start of a single annealing chain, chosen from the data by a pilot (docs/optimizer.md, "Large TINs:
// one chain and its pilot").
//
// Up to 200 k triangles the default anneals hot and cold chains and keeps the lower F. A larger TIN anneals
// one chain (a second would double the optimiser's memory), and neither start wins on every terrain: hot
// reaches the creases of dense data without points on them, cold keeps broad planar facets sampled sparsely.
// So a hot and a cold chain first anneal the same few windows of the TIN, and greedy descent settles them
// too. The whole TIN then gets
//
//   greedy descent  unless  min(F_hot, F_cold) < (1 - kPilotMargin) * F_greedy        over the roughest windows
//                       or  F_cold < (1 - kPilotMargin) * F_greedy                     over the spread windows,
//   else a hot start  when  F_hot < (1 - kPilotMargin) * F_cold   over the roughest windows,  else a cold one.
//
// Annealing that beats greedy neither where the TIN is roughest nor elsewhere is not worth ten times
// greedy's time; on sparse planar facets (a town of roofs) one cold chain, nearly frozen there, also ends
// truer by best-first.
//
// A window is a run of consecutive triangles in Hilbert order, so a compact patch. The TIN is cut into runs
// of equal length. The kPilotWindows runs with the highest F (E^c at the options' gamma, edges inside a run)
// are the roughest windows, which hold the creases where the two starts differ. As many more, spread evenly
// along the curve, show what the rest is like; they get the cold chain and greedy only.
#pragma once
#include <array>
#include <cstddef>
#include <vector>

#include "optimize/optimize.h"

namespace tinopt {

inline constexpr std::size_t kPilotMinTriangles = 200'001;   // where the automatic chain count is 1
inline constexpr int kPilotWindows = 4;
inline constexpr std::size_t kPilotWindowMin = 2'000, kPilotWindowMax = 12'000;  // triangles
inline constexpr std::size_t kPilotRuns = 64;  // runs the TIN is cut into, where windows stay under 12 k
inline constexpr double kPilotMargin = 0.01;  // annealing, then a hot start, must win by 1 % of the windows' F

// Whether the default would anneal one chain with an automatic start, which the pilot then chooses.
bool wants_pilot(const OptimizeOptions& o, std::size_t triangles);

// The rule above, on the windows' energies.
PilotStart pilot_choice(const PilotReport& p);

// Anneals the windows of `tin` (in Hilbert order; old_vertex maps its vertices to the caller's numbering,
// in which o.locked_edges are given) and settles them by greedy descent, and decides.
PilotReport run_pilot(const Tin& tin, const std::vector<Index>& old_vertex, const OptimizeOptions& o);

}  // namespace tinopt
