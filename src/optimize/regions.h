// Splitting a TIN in two halves that two threads can optimise at once without touching each other's data.
//
// The triangles (in Hilbert order, so each half is one compact area) are cut in two at `offset`. A vertex
// belongs to a half when all its triangles do, else to the border; an edge to a half when both its ends
// do. A swap whose four corners belong to one half reads and writes only that half's triangles, edges
// and vertices, and a vertex keeps its half while only its own half swaps — so the two halves run in
// parallel and the result does not depend on timing. Edges of neither half wait for a later pass.
#pragma once
#include <cstdint>
#include <vector>

#include "optimize/swap.h"

namespace tinopt {

inline constexpr std::uint8_t kBorder = 2;
// Below this many edges one thread does it all: the border would cost more than the second core saves.
// Unlike kTwoThreadItems (core/fork_join.h) this picks the algorithm (one region or two, one best-first
// order or tiles; and which annealing chains run side by side), so it is part of what --threads means
// and changing it changes results.
inline constexpr std::size_t kParallelEdges = 50'000;

struct Split {
  std::vector<std::uint8_t> owner;        // per vertex: 0, 1 or kBorder
  std::vector<std::uint8_t> edge_region;  // per interior edge: the half both its ends belong to, or kBorder
  std::vector<std::uint8_t> seen[2];      // working space: the halves each vertex has triangles in
};

void split_in_two(const OptMesh& m, std::size_t offset, Split& split);

// The same idea with many parts: the Hilbert-ordered triangles, from `offset` on and round, cut into
// `tiles` (at most 253) runs of equal length, each a compact area small enough for the caches. A vertex
// belongs to a tile when all its triangles do, else to the border (kTileBorder); edges as above. Tiles
// lists each tile's interior edges, or with `among` (ascending) only those of its edges.
inline constexpr std::uint8_t kTileBorder = 255;
struct Tiles {
  std::vector<std::uint8_t> owner;       // per vertex: tile id or kTileBorder
  std::vector<std::vector<Index>> edges;  // the interior edges of each tile, ascending
};
void split_in_tiles(const OptMesh& m, std::size_t tiles, std::size_t offset, Tiles& out,
                    const std::vector<Index>* among = nullptr);

// The tile both current ends of edge e belong to, or kTileBorder.
inline std::uint8_t edge_tile(const OptMesh& m, const std::uint8_t* owner, Index e) {
  const Index h = m.edge_half[e];
  const Triangle& t = m.tin->triangles[h / 3];
  const std::uint8_t a = owner[t[next3(h % 3)]];
  return a == owner[t[prev3(h % 3)]] ? a : kTileBorder;
}

// Whether both current ends of edge e belong to `half` (reads only rows that the other half never writes).
inline bool owned_by(const OptMesh& m, const std::uint8_t* owner, std::uint8_t half, Index e) {
  const Index h = m.edge_half[e];
  const Triangle& t = m.tin->triangles[h / 3];
  return owner[t[next3(h % 3)]] == half && owner[t[prev3(h % 3)]] == half;
}

}  // namespace tinopt
