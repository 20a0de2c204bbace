// Topology-preserving simplification of contour lines (CGAL Polyline_simplification_2, confined to
// contour_simplify.cpp).
#pragma once
#include <vector>

#include "contour/contour.h"

namespace tinopt {

// Removes vertices while every removed vertex stays within `tolerance` (XY distance) of the simplified
// line, over all curves of all levels together in one constrained triangulation, so that no curve comes to
// cross another or itself. Ends of open curves (on the TIN boundary), points shared by curves, and three
// points of each closed curve are kept, so closed curves stay closed rings. tolerance <= 0: unchanged.
std::vector<ContourLine> simplify_contours(std::vector<ContourLine> lines, double tolerance);

}  // namespace tinopt
