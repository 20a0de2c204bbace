#include "optimize/regions.h"

#include <algorithm>

#include "core/fork_join.h"

namespace tinopt {

void split_in_two(const OptMesh& m, std::size_t offset, Split& s) {
  const Tin& tin = *m.tin;
  const std::size_t nt = tin.triangles.size(), nv = tin.vertices.size();
  // Which halves each vertex has triangles in (bit 0, bit 1), from two passes over two ranges of
  // triangles, one per thread, each into its own array: no shared writes, and the same answer as one pass.
  // This runs every level while the other core waits, so it is worth two threads.
  const bool split = worth_two_threads(nt);
  s.seen[0].assign(nv, 0);
  if (split) s.seen[1].assign(nv, 0);
  in_halves(split, [&](int k) {
    const HalfRange r = half_of(nt, k, split);
    std::uint8_t* seen = s.seen[k].data();
    for (std::size_t t = r.begin; t < r.end; ++t) {
      const std::uint8_t bit = (t + nt - offset % nt) % nt < nt / 2 ? 1 : 2;
      for (Index v : tin.triangles[t]) seen[v] |= bit;
    }
  });
  s.owner.resize(nv);
  for_halves(nv, [&](std::size_t lo, std::size_t hi) {
    for (std::size_t v = lo; v < hi; ++v) {
      const std::uint8_t bits = split ? s.seen[0][v] | s.seen[1][v] : s.seen[0][v];
      s.owner[v] = bits == 1 ? 0 : bits == 2 ? 1 : bits == 3 ? kBorder : 255;
    }
  });
  s.edge_region.resize(m.edges());
  for_halves(m.edges(), [&](std::size_t lo, std::size_t hi) {
    for (std::size_t e = lo; e < hi; ++e) {
      const auto id = static_cast<Index>(e);
      s.edge_region[e] = owned_by(m, s.owner.data(), 0, id) ? 0 : owned_by(m, s.owner.data(), 1, id) ? 1 : kBorder;
    }
  });
}

void split_in_tiles(const OptMesh& m, std::size_t tiles, std::size_t offset, Tiles& out,
                    const std::vector<Index>* among) {
  const Tin& tin = *m.tin;
  const std::size_t nt = tin.triangles.size();
  tiles = std::clamp<std::size_t>(tiles, 1, kTileBorder - 1);
  constexpr std::uint8_t unset = kTileBorder - 1;  // never a tile id: ids stay below tiles <= 253
  out.owner.assign(tin.vertices.size(), unset);
  for (std::size_t t = 0; t < nt; ++t) {
    const auto tile = static_cast<std::uint8_t>((t + nt - offset % nt) % nt * tiles / nt);
    for (Index v : tin.triangles[t]) out.owner[v] = out.owner[v] == unset || out.owner[v] == tile ? tile : kTileBorder;
  }
  out.edges.assign(tiles, {});
  auto list = [&](Index e) {
    if (const std::uint8_t a = edge_tile(m, out.owner.data(), e); a < tiles) out.edges[a].push_back(e);
  };
  if (among)
    for (Index e : *among) list(e);
  else
    for (Index e = 0; e < static_cast<Index>(m.edges()); ++e) list(e);
}

}  // namespace tinopt
