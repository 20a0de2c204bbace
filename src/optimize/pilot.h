// The start of a single annealing chain, chosen from the data by a pilot (docs/optimizer.md, "Large TINs:
// one chain and its pilot").
//
// Up to 200 k triangles the default anneals hot and cold chains and keeps the lower F. A larger TIN anneals
// one chain (a second would double the optimiser's memory), and neither start wins on every terrain: hot
// reaches the creases of dense data without points on them, cold keeps broad planar facets sampled sparsely.
// So a hot and a cold chain first anneal the same few windows of the TIN, and the whole TIN starts hot when
// the hot chain ends with a clearly lower F over the windows:
//
//   hot  <=>  sum F_hot < (1 - kPilotMargin) * sum F_cold   over the windows.
//
// A window is a run of consecutive triangles in Hilbert order, so a compact patch. The TIN is cut into runs
// of equal length and the kPilotWindows runs with the highest F (E^c at the options' gamma, edges inside a
// run) are annealed: the roughest patches, which hold the creases where the two starts differ.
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
inline constexpr double kPilotMargin = 0.01;  // a hot start must win by 1 % of the windows' F

// Whether the default would anneal one chain with an automatic start, which the pilot then chooses.
bool wants_pilot(const OptimizeOptions& o, std::size_t triangles);

// Anneals the windows of `tin` (in Hilbert order; old_vertex maps its vertices to the caller's numbering,
// in which o.locked_edges are given) with one hot and one cold chain each, and decides the start.
PilotReport run_pilot(const Tin& tin, const std::vector<Index>& old_vertex, const OptimizeOptions& o);

}  // namespace tinopt
