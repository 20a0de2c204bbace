// Points -> 2D Delaunay TIN (CGAL), converted into the compact Tin; with breaklines and boundaries, the
// constrained Delaunay TIN (triangulate/constrained.cpp), clipped to the boundary and trimmed by max_edge.
#pragma once
#include <array>
#include <cstddef>
#include <vector>

#include "core/constraints.h"
#include "core/duplicates.h"
#include "core/progress.h"
#include "core/tin.h"
#include "triangulate/line_arrangement.h"

namespace tinopt {

struct TriangulateOptions {
  DuplicatePolicy duplicates = DuplicatePolicy::Mean;
  // Triangles with an edge longer than this are removed (0: none), so that bays and voids open up;
  // triangulate/trim.h says which ones stay. Constraint segments longer than this are split first.
  double max_edge = 0;
  bool trim_long = true;  // false: max_edge splits the constraint segments only; the caller trims (tiles run,
                          // once the triangles it trims are final)
  // Boundary triangles whose apex lies closer to their boundary edge than this × its length are hull
  // slivers of nearly collinear outline points, removed (triangulate/trim.h; 0: the convex hull stays).
  // 1e-3 is the smallest that gives every measured grid exactly its own triangles (lon/lat DEMs, a rotated
  // grid rounded to mm), and below every hull triangle of the analytic terrains' samplings (docs/architecture.md).
  double sliver_ratio = 1e-3;
};

struct TriangulateResult {
  Tin tin;                                    // vertices: the distinct points, in input order
  std::size_t input_points = 0;
  std::size_t duplicates_merged = 0;          // input points folded into another with the same XY
  std::vector<std::int32_t> vertex_of_input;  // input point i became tin.vertices[vertex_of_input[i]] (kNone:
                                              // dropped outside the boundary); empty: i
  double seconds_insert = 0;                  // CGAL spatial sort + insertion
  double seconds_convert = 0;                 // duplicates merged + conversion to the compact Tin

  // With constraints (all zero or empty without). tin.vertices holds the kept data points first, in
  // input order, then the vertices the constraints added.
  std::vector<std::array<Index, 2>> constrained_edges;  // TIN edges on a breakline or ring (vertex pairs, a < b)
  std::vector<std::vector<Index>> breakline_vertices;  // each breakline as its chain of TIN vertices (split where
                                                      // it leaves the boundary), for writers that keep them
  std::vector<std::size_t> breakline_chain_lines;     // the breakline of each chain (index into Constraints::breaklines)
  std::size_t constraint_vertices = 0;      // vertices added by breakline and ring points
  std::size_t split_vertices = 0;           // of them, added to split segments longer than max_edge
  std::size_t constraint_on_points = 0;     // breakline/ring points at the XY of a data point (a 3D one sets its z)
  std::size_t draped_vertices = 0;          // of the 2D lines' points, heights taken from the TIN of the points
  std::size_t intersection_vertices = 0;    // where constraints cross: z is the mean of the crossing 3D lines' z
                                            // there (of the draped 2D lines' where no 3D line crosses)
  double intersection_z_spread = 0;         // the largest difference between those lines' z at a crossing
  // Per TIN vertex: -1 for a data point's, else its LineArrangement::number (triangulate/line_arrangement.h),
  // the same whatever points are given. Tiled runs name vertices by it.
  std::vector<std::int64_t> constraint_vertex_number;
  std::size_t line_points = 0;              // points of all the lines, as given
  std::vector<char> line_vertex_added;      // per vertex of the lines' arrangement: 1 when it made a TIN vertex
                                            // of its own (before clipping), 0 on a data point or not inserted
  std::size_t points_outside = 0;           // input points outside the boundary: dropped (vertex_of_input kNone)
  std::size_t max_edge_removed = 0;         // triangles removed by max_edge
  std::size_t max_edge_kept = 0;            // longer than max_edge but kept (triangulate/trim.h)
  std::size_t slivers_removed = 0;          // hull slivers removed (sliver_ratio)
};

// Delaunay triangulation of the XY projection. Throws Error when fewer than 3 distinct points remain,
// when all points are collinear, or on a duplicate with DuplicatePolicy::Error.
// The points are taken by value: move them in when they are no longer needed, to save a copy.
TriangulateResult triangulate(std::vector<Vec3> points, const TriangulateOptions& options = {},
                              const ProgressFn& progress = {});

// The height at (x, y) on the triangle `corners` of a TIN (plane through them), in bits that do not depend on
// the order the corners come in, nor on which of two triangles a point on their edge was found in.
double height_on(std::array<Vec3, 3> corners, double x, double y);

// Where each of `at` falls on the Delaunay TIN of `points` (the one triangulate() builds, duplicates merged by
// the policy): the triangle's corners and the height there (height_on), or inside false outside the hull.
struct DrapeHit {
  bool inside = false;
  std::array<Vec3, 3> corners{};
  double z = 0;
};
std::vector<DrapeHit> drape_points(std::vector<Vec3> points, const std::vector<Vec3>& at, DuplicatePolicy duplicates);

// As above, with the constraints: without any (and max_edge and sliver_ratio 0) exactly the Delaunay TIN above. Crossing
// constraints meet at a new vertex. Throws Error naming the line (`where`) for a 2D line point outside the
// points' hull (no height to drape), and for a boundary that leaves no triangle.
TriangulateResult triangulate(std::vector<Vec3> points, const Constraints& constraints,
                              const TriangulateOptions& options = {}, const ProgressFn& progress = {});

// As above, with the lines arranged already (their 2D lines draped): the whole arrangement, or a tile's part
// of it in the whole one's order (pipeline/tile_lines.h), which gives the same TIN where its pieces are all
// those that reach it. The counts cover the vertices given.
TriangulateResult triangulate(std::vector<Vec3> points, const LineArrangement& lines,
                              const TriangulateOptions& options = {}, const ProgressFn& progress = {});

}  // namespace tinopt
