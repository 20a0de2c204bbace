// A round contour interval for a height range, for when the user gives none.
#pragma once

namespace tinopt {

// The interval from the series 1, 2, 2.5, 5 x 10^k that gives the number of levels in [zmin, zmax]
// closest to 30; the series' steps are at most 2x, so there is always one with 20 to 40 levels for a
// range of at least one interval. Returns 1 when zmax <= zmin (a flat TIN has no curves anyway).
double auto_contour_interval(double zmin, double zmax);

}  // namespace tinopt
