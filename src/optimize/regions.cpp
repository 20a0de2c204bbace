#include "optimize/regions.h"

#include <algorithm>

namespace tinopt {

void split_in_two(const OptMesh& m, std::size_t offset, Split& s) {
  const Tin& tin = *m.tin;
  const std::size_t nt = tin.triangles.size();
  s.owner.assign(tin.vertices.size(), 255);
  for (std::size_t t = 0; t < nt; ++t) {
    const std::uint8_t half = (t + nt - offset % nt) % nt < nt / 2 ? 0 : 1;
    for (Index v : tin.triangles[t]) s.owner[v] = s.owner[v] == 255 || s.owner[v] == half ? half : kBorder;
  }
  s.edge_region.resize(m.edges());
  for (Index e = 0; e < static_cast<Index>(m.edges()); ++e)
    s.edge_region[e] = owned_by(m, s.owner.data(), 0, e) ? 0 : owned_by(m, s.owner.data(), 1, e) ? 1 : kBorder;
}

void split_in_tiles(const OptMesh& m, std::size_t tiles, Tiles& out) {
  const Tin& tin = *m.tin;
  const std::size_t nt = tin.triangles.size();
  tiles = std::clamp<std::size_t>(tiles, 1, kTileBorder - 1);
  constexpr std::uint8_t unset = kTileBorder - 1;  // never a tile id: ids stay below tiles <= 253
  out.owner.assign(tin.vertices.size(), unset);
  for (std::size_t t = 0; t < nt; ++t) {
    const auto tile = static_cast<std::uint8_t>(t * tiles / nt);
    for (Index v : tin.triangles[t]) out.owner[v] = out.owner[v] == unset || out.owner[v] == tile ? tile : kTileBorder;
  }
  out.edges.assign(tiles, {});
  for (Index e = 0; e < static_cast<Index>(m.edges()); ++e)
    if (const std::uint8_t a = edge_tile(m, out.owner.data(), e); a < tiles) out.edges[a].push_back(e);
}

}  // namespace tinopt
