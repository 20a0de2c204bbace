// The breaklines and rings on their own, before any data point: the vertices they make (their points, the
// points splitting segments longer than max_edge, their crossings), numbered once, and the pieces between
// consecutive vertices along each line. The constrained TIN (triangulate/delaunay.h) inserts these vertices
// and pieces; a tile of a tiled run inserts only the pieces near it (pipeline/tiles.h), and its vertices
// still carry the numbers that name them in every other tile.
#pragma once
#include <cstdint>
#include <vector>

#include "core/constraints.h"
#include "core/tin.h"
#include "core/vec3.h"

namespace tinopt {

struct LineArrangement {
  enum Kind : std::uint8_t { kPoint3d = 0, kPoint2d = 1, kSplit = 2, kCrossing = 3 };  // what made a vertex
  struct Piece {
    Index a = 0, b = 0;       // vertices, along the line's direction
    std::uint32_t line = 0;   // index over the breaklines, then the rings
    bool ring = false, has_z = true;
  };
  // Per vertex. Its z: the last 3D line point's there, else the first line point's (a 2D line's draped
  // height), linear along the segment for a split point, at a crossing the mean over the 3D lines through
  // it (the draped 2D lines' where none passes: surveyed heights win).
  std::vector<Vec3> vertices;
  // TriangulateResult::constraint_vertex_number: a line point's position over all line points (the first
  // of the same XY), then the split positions, then the crossings in the order met (lines in order, each
  // from its start). Independent of the points, so that every tile names a vertex alike.
  std::vector<std::int64_t> number;
  std::vector<std::uint8_t> kind;
  std::vector<std::uint8_t> sets_z;  // 1: a 3D line point is here; it sets the z of a data point at its XY
  std::vector<double> z_spread;      // at a crossing, the largest difference between the lines' z (else 0)
  std::vector<Piece> pieces;         // the lines in order, each from its start; none crosses another
  std::vector<Index> line_vertex;    // per line point (breaklines, then rings, each in order): its vertex
  std::vector<std::uint8_t> line_first;  // per line point: 1 when it made its vertex (no earlier one at its XY)
  // The same per vertex, which is all that the counts of docs/report.md read (a tile's choice of the
  // arrangement, pipeline/tile_lines.h, has only these): the line points at it, and 1 when one of them made it.
  std::vector<std::uint32_t> points_at;
  std::vector<std::uint8_t> made;
  std::size_t breaklines = 0;            // lines [0, breaklines) are breaklines, the rest rings
  std::size_t lines = 0;
  // A tile's part of the arrangement (pipeline/tile_lines.h) leaves out the rings far from the tile. Those put
  // the whole tile on one side; beyond_inside says inside (an odd number of them enclose it), so that the TIN's
  // outside counts as inside once more. Such a TIN may come out empty: the tile lies outside the rings.
  bool part = false, beyond_inside = false;
  bool empty() const { return lines == 0; }
};

// The arrangement of the lines, their z given (2D lines draped already: Constraints::draped, or the z the
// caller put in). max_edge > 0 splits longer segments evenly. Throws Error naming a line of fewer than 2
// points.
LineArrangement arrange_lines(const Constraints& c, double max_edge);

}  // namespace tinopt
