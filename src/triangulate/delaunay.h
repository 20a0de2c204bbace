// Points -> 2D Delaunay TIN (CGAL), converted into the compact Tin.
#pragma once
#include <cstddef>
#include <vector>

#include "core/duplicates.h"
#include "core/progress.h"
#include "core/tin.h"

namespace tinopt {

struct TriangulateOptions {
  DuplicatePolicy duplicates = DuplicatePolicy::Mean;
};

struct TriangulateResult {
  Tin tin;                                    // vertices: the distinct points, in input order
  std::size_t input_points = 0;
  std::size_t duplicates_merged = 0;          // input points folded into another with the same XY
  std::vector<std::int32_t> vertex_of_input;  // input point i became tin.vertices[vertex_of_input[i]]; empty: i
  double seconds_insert = 0;                  // CGAL spatial sort + insertion
  double seconds_convert = 0;                 // duplicates merged + conversion to the compact Tin
};

// Delaunay triangulation of the XY projection. Throws Error when fewer than 3 distinct points remain,
// when all points are collinear, or on a duplicate with DuplicatePolicy::Error.
// The points are taken by value: move them in when they are no longer needed, to save a copy.
TriangulateResult triangulate(std::vector<Vec3> points, const TriangulateOptions& options = {},
                              const ProgressFn& progress = {});

}  // namespace tinopt
