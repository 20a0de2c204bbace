// Height curves (contour lines) of a TIN's piecewise-linear surface: marching triangles, then stitching
// the per-triangle segments into maximal polylines.
//
// A vertex with z == level counts as above the level (GDAL's rule), so a level through vertices or along
// an edge never forks or leaves a gap. Each crossing point is computed from the edge's endpoints sorted by
// z, so both triangles of an edge produce bit-identical points. The high side of every curve is on its
// right (GDAL's convention).
#pragma once
#include <cstddef>
#include <vector>

#include "progress.h"
#include "tin.h"
#include "vec3.h"

namespace tinopt {

struct ContourLevels {
  double interval = 0;          // > 0: every level offset + k * interval inside the z range
  double offset = 0;            // base of the interval levels
  std::vector<double> fixed;    // explicit levels; used instead of interval when not empty
};

// The levels that fall inside [zmin, zmax], ascending; throws Error when neither interval nor fixed
// levels are given, or when the interval would give more than max_levels levels.
std::vector<double> contour_levels(double zmin, double zmax, const ContourLevels& spec,
                                   std::size_t max_levels = 100000);

struct ContourLine {
  double level = 0;
  std::size_t level_index = 0;  // position of `level` in the levels passed to contour()
  bool closed = false;          // closed: points.front() == points.back()
  std::vector<Vec3> points;     // z == level
};

// All curves of all levels; lines ordered by level, then by a deterministic rule (same TIN, same output).
std::vector<ContourLine> contour(const Tin& tin, const std::vector<double>& levels, const ProgressFn& progress = {});

}  // namespace tinopt
