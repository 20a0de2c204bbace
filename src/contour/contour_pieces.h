// Contours of a tiled run (issue 15): each tile contours only the triangles it owns, as a sub-TIN, and writes
// the pieces of curves that its seams cut; the merge joins the pieces by topology, never by coordinates.
//
// A piece ends where its curve leaves the sub-TIN, on an edge. The tile on the other side of that edge has a
// piece that starts on the same edge at the same level, and both computed the crossing from the same two
// vertices (contour.h: sorted by z), so the two crossing points are bit-identical. Joining therefore matches
// (level index, edge as a pair of global vertex ids) exactly: no tolerance, no forks, no gaps.
#pragma once
#include <array>
#include <cstddef>
#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

#include "contour/contour.h"
#include "core/tin.h"
#include "core/vec3.h"

namespace tinopt {

// A piece of a curve cut at a tile seam, with its ends named by global vertex ids.
struct ContourPiece {
  std::size_t level_index = 0;  // position of `level` in the (global) levels
  double level = 0;
  bool closed = false;          // the whole curve lies in the tile: points.front() == points.back()
  // The end edges as sorted pairs of global vertex ids (smaller first; unused, zero, when closed): the piece
  // enters its first triangle through `from` and leaves its last one through `to`. points.front() is the
  // crossing on `from` and points.back() the crossing on `to`.
  std::array<std::uint64_t, 2> from{}, to{};
  // Cleaned as contour() cleans (contour.h), except that an open piece that collapses onto one point (a
  // vertex on the level between two seam edges) is kept as that single point: it links its neighbours.
  std::vector<Vec3> points;
};

// contour() of a part of a TIN, each vertex v of `part` known globally as vertex_ids[v]. `part` holds the
// owned triangles with their neighbours among them (build_neighbours), so the seams are its boundary.
// Pieces come in contour()'s order (by level, then by the lowest-numbered triangle of `part`). Throws Error
// when vertex_ids does not have one id per vertex, and as contour() does.
std::vector<ContourPiece> contour_pieces(const Tin& part, const std::vector<double>& levels,
                                         const std::vector<std::uint64_t>& vertex_ids, int threads = 1);

// A piece end that matched nothing: where its line stops, and on which edge.
struct LooseEnd {
  std::size_t level_index = 0;
  double level = 0;
  std::array<std::uint64_t, 2> edge{};  // sorted global vertex ids, as in ContourPiece
  Vec3 at{};                            // the crossing on that edge
};

struct JoinReport {
  std::size_t pieces = 0;      // pieces passed in
  std::size_t joins = 0;       // piece ends joined to the start of another (or the same) piece
  std::size_t loose_ends = 0;  // piece ends that match nothing: fine on the boundary of the whole TIN
  std::vector<LooseEnd> loose; // those ends, for the caller to check against the boundary
};

// Joins pieces whose end edge and level match (piece A's `to` == piece B's `from`, same level_index): the
// shared crossing point is kept once. Pieces that come back to their start become closed rings. Each joined
// line then gets contour()'s clean-up (repeats and spurs at the joins); a line that collapses is dropped, so
// the lines equal contour()'s of the whole TIN, point for point (rings possibly starting elsewhere).
//
// Canonical output, the same whatever order the pieces (tiles) arrive in:
//   - a closed ring starts at its lexicographically smallest rotation, comparing points by (x, y, z) in IEEE
//     total order; direction stays (high side on the right), front() == back() as always;
//   - the lines are sorted by level_index, then by their point sequences compared lexicographically the same
//     way (a shorter prefix first), then open before closed.
// The lines' from_edge / to_edge are {kNone, kNone}: the ends are global ids; the report counts the loose ones.
// Throws Error naming the level and the edge when two pieces start (or two end) on the same (level, edge),
// which means the tiles overlap, or when two joined ends disagree on the level or on the crossing point
// (the tiles disagree on the TIN).
std::vector<ContourLine> join_pieces(std::vector<ContourPiece> pieces, JoinReport* report = nullptr);

// Pieces as a compact binary file for the tiles (little-endian; doubles stored bit-exact):
//   "TINOPTCP" (8 bytes), u32 version (1), u64 number of pieces, then per piece:
//   u64 level_index, f64 level, u8 closed (0 or 1), u64 from[2], u64 to[2], u64 number of points, and the
//   points as f64 x, y, z each.
void write_pieces(std::ostream& out, const std::vector<ContourPiece>& pieces);

// Reads what write_pieces wrote. Throws Error naming `source` and the byte offset on a wrong magic or version,
// a count above the limits (kMaxPieces, kMaxPiecePoints), a closed flag other than 0 or 1, a truncated file or
// bytes after the last piece. Memory grows with the bytes actually read, never with what a header claims.
std::vector<ContourPiece> read_pieces(std::istream& in, const std::string& source);

inline constexpr std::uint64_t kMaxPieces = std::uint64_t{1} << 32;
inline constexpr std::uint64_t kMaxPiecePoints = std::uint64_t{1} << 32;

}  // namespace tinopt
