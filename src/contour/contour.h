// Height curves (contour lines) of a TIN's piecewise-linear surface: marching triangles, then stitching
// the per-triangle segments into maximal polylines.
//
// A vertex with z == level counts as above the level (GDAL's rule), so a level through vertices or along
// an edge never forks or leaves a gap. Each crossing point is computed from the edge's endpoints sorted by
// z, so both triangles of an edge produce bit-identical points. The high side of every curve is on its
// right (GDAL's convention).
#pragma once
#include <array>
#include <cstddef>
#include <vector>

#include "core/progress.h"
#include "core/tin.h"
#include "core/vec3.h"

namespace tinopt {

struct ContourLevels {
  double interval = 0;          // > 0: every level offset + k * interval inside the z range
  double offset = 0;            // base of the interval levels
  std::vector<double> fixed;    // explicit levels; used instead of interval when not empty
};

// The levels that fall inside [zmin, zmax], ascending; throws Error when neither interval nor fixed
// levels are given, or when the interval would give more than max_levels levels.
// Interval levels are offset + k * interval for integer k (never accumulated); fixed levels are sorted,
// deduplicated, and those outside [zmin, zmax] dropped (they would give no curve anyway). A level equal to
// zmin gives no curve either: nothing lies below it.
std::vector<double> contour_levels(double zmin, double zmax, const ContourLevels& spec,
                                   std::size_t max_levels = 100000);

// The number of a level for index contours: k of offset + k * interval, or the level's position among
// the sorted, deduplicated fixed levels. Index contours are those with k % N == 0, so they do not depend
// on which levels the TIN's z range happens to cover.
long long contour_level_number(double level, const ContourLevels& spec);

struct ContourLine {
  double level = 0;
  std::size_t level_index = 0;  // position of `level` in the levels passed to contour()
  bool closed = false;          // closed: points.front() == points.back()
  std::vector<Vec3> points;     // z == level
  // The topological ends of an open curve: the edges (vertex pairs of the TIN passed to contour(), smaller
  // index first) through which it enters its first triangle and leaves its last one. That is a boundary edge
  // (no neighbour), or the edge to an inconsistently wound neighbour. points.front() is the crossing on
  // from_edge and points.back() the crossing on to_edge, bit for bit: the clean-up only removes repeats and
  // spur tips between the ends, never an end itself (a spur at an end, P Q P, keeps the first P, which is the
  // same point). {kNone, kNone} for closed curves, and in the lines of join_pieces() (contour_pieces.h).
  std::array<Index, 2> from_edge{kNone, kNone}, to_edge{kNone, kNone};
};

// All curves of all levels (ascending, as contour_levels() gives them); lines ordered by level, then by
// the lowest-numbered triangle they pass through (same TIN, same output). Needs tin.neighbours.
// A closed curve has front() == back(); an open one ends on the TIN boundary at both ends. No two
// consecutive points are equal. Where the level runs exactly through vertices a curve may touch itself or
// another curve of the same level at such a vertex (it never crosses); a curve that collapses onto a
// point, or a spur that runs along an edge at the level and back, is dropped (it encloses nothing).
// Triangles are taken as counter-clockwise in XY; a TIN wound clockwise overall gives the same curves.
std::vector<ContourLine> contour(const Tin& tin, const std::vector<double>& levels, const ProgressFn& progress = {},
                                 int threads = 2);

}  // namespace tinopt
