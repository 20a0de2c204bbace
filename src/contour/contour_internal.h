// What contour() and contour_pieces() share; not for other layers.
#pragma once
#include <vector>

#include "contour/contour.h"

namespace tinopt::contour_detail {

// Drops consecutive repeats and spurs (P, Q, P -> P): both come from levels running exactly through vertices
// or along edges, where the crossings of several edges coincide. The result is the walk's unique reduced form
// (removing repeats and backtracks in any order gives the same), so cleaning parts and then their concatenation
// equals cleaning the whole. An open walk keeps its first and last point (only points between them go);
// one left with fewer than 2 points is cleared, unless keep_point. A closed walk (front() == back()) is also
// reduced across its seam and cleared when fewer than 3 distinct points remain.
void clean(std::vector<Vec3>& p, bool closed, bool keep_point = false);

// contour(); with keep_points an open curve that collapses onto one point is kept as that point (a piece of
// a longer curve, cut at a tile seam, may be just a vertex on the level between two seam edges).
std::vector<ContourLine> trace_curves(const Tin& tin, const std::vector<double>& levels, const ProgressFn& progress,
                                      int threads, bool keep_points);

}  // namespace tinopt::contour_detail
