#include "regions.h"

namespace tinopt {

void split_in_two(const OptMesh& m, std::size_t offset, Split& s) {
  const Tin& tin = *m.tin;
  const std::size_t nt = tin.triangles.size();
  s.owner.assign(tin.vertices.size(), 255);
  for (std::size_t t = 0; t < nt; ++t) {
    const std::uint8_t half = (t + nt - offset % nt) % nt < nt / 2 ? 0 : 1;
    for (Index v : tin.triangles[t]) s.owner[v] = s.owner[v] == 255 || s.owner[v] == half ? half : kBorder;
  }
  s.edges[0].clear();
  s.edges[1].clear();
  for (Index e = 0; e < static_cast<Index>(m.edges()); ++e)
    for (std::uint8_t half : {0, 1})
      if (owned_by(m, s.owner.data(), half, e)) s.edges[half].push_back(e);
}

}  // namespace tinopt
