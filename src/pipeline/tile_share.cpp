#include "pipeline/tile_share.h"

#include <algorithm>

namespace tinopt {

std::vector<char> owned_triangles(const TileJob& job, const TileGrid& grid, const Tin& tin,
                                  const std::vector<std::uint64_t>& vid, int tile) {
  std::vector<char> owned(tin.triangles.size(), 0);
  for (std::size_t t = 0; t < tin.triangles.size(); ++t) {
    const Triangle& tri = tin.triangles[t];
    // Sorted before summing: the same bits whichever corner a tile lists first.
    std::array<double, 3> xs{}, ys{};
    for (int k = 0; k < 3; ++k) xs[k] = tin.vertices[tri[k]].x, ys[k] = tin.vertices[tri[k]].y;
    std::sort(xs.begin(), xs.end());
    std::sort(ys.begin(), ys.end());
    const TileKey key = grid.tile_of((xs[0] + xs[1] + xs[2]) / 3, (ys[0] + ys[1] + ys[2]) / 3);
    int owner = job.tile_at(key.col, key.row);
    if (owner < 0) {
      const std::uint64_t first = std::min({vid[tri[0]], vid[tri[1]], vid[tri[2]]}) >> kTileIdShift;
      owner = first == kConstraintTile ? -1 : static_cast<int>(first);
    }
    // Corners the lines made only: the tile that holds the first of them that a tile holds, else tile 0. A
    // tile that holds a corner meets the triangle, which is final there, and its rings' side holds there too.
    if (owner < 0) {
      std::array<Index, 3> corners = tri;
      std::sort(corners.begin(), corners.end(), [&](Index a, Index b) { return vid[a] < vid[b]; });
      owner = 0;
      for (Index c : corners) {
        const TileKey k = grid.tile_of(tin.vertices[c].x, tin.vertices[c].y);
        if (const int holder = job.tile_at(k.col, k.row); holder >= 0) {
          owner = holder;
          break;
        }
      }
    }
    owned[t] = owner == tile;
  }
  return owned;
}

namespace {

// The triangles flagged in `kept`, renumbered over the vertices they use in order of first use; `used` gives
// each new vertex's old index. Counted first, so that every array has its final size: sub-TINs and contour
// parts are made at a tile's peak.
struct Renumbered {
  std::vector<Triangle> triangles;
  std::vector<Index> used;
};
Renumbered renumber(std::size_t n_vertices, const std::vector<Triangle>& triangles, const std::vector<char>& kept) {
  Renumbered r;
  std::vector<Index> local(n_vertices, kNone);
  std::size_t n_kept = 0, n_used = 0;
  for (std::size_t t = 0; t < triangles.size(); ++t)
    if (kept[t]) {
      ++n_kept;
      for (Index v : triangles[t]) n_used += local[v] == kNone ? (local[v] = 0, 1) : 0;
    }
  r.triangles.reserve(n_kept);
  r.used.reserve(n_used);
  std::fill(local.begin(), local.end(), kNone);
  for (std::size_t t = 0; t < triangles.size(); ++t) {
    if (!kept[t]) continue;
    Triangle& mapped = r.triangles.emplace_back();
    for (int k = 0; k < 3; ++k) {
      const Index v = triangles[t][k];
      if (local[v] == kNone) {
        local[v] = static_cast<Index>(r.used.size());
        r.used.push_back(v);
      }
      mapped[k] = local[v];
    }
  }
  return r;
}

}  // namespace

SubTin sub_tin(const Tin& tin, const VertexTest& free) {
  std::vector<char> is_free(tin.vertices.size()), kept(tin.triangles.size());
  for (std::size_t v = 0; v < tin.vertices.size(); ++v) is_free[v] = free(tin.vertices[v]);
  for (std::size_t t = 0; t < tin.triangles.size(); ++t) {
    const Triangle& tri = tin.triangles[t];
    kept[t] = is_free[tri[0]] || is_free[tri[1]] || is_free[tri[2]];
  }
  std::vector<char>().swap(is_free);
  Renumbered r = renumber(tin.vertices.size(), tin.triangles, kept);
  SubTin s;
  s.tin.vertices.reserve(r.used.size());
  for (Index v : r.used) s.tin.vertices.push_back(tin.vertices[v]);
  s.vertex = std::move(r.used);
  s.tin.triangles = std::move(r.triangles);
  s.triangle.reserve(s.tin.triangles.size());
  for (std::size_t t = 0; t < kept.size(); ++t)
    if (kept[t]) s.triangle.push_back(static_cast<Index>(t));
  s.tin.crs = tin.crs;
  if (!s.tin.triangles.empty()) build_neighbours(s.tin, "tile");
  return s;
}

void lock_in_sub(const SubTin& sub, const std::vector<std::array<Index, 2>>& edges, std::vector<std::array<Index, 2>>& locked) {
  if (edges.empty()) return;
  Index most = 0;
  for (Index v : sub.vertex) most = std::max(most, v);
  std::vector<Index> local(static_cast<std::size_t>(most) + 1, kNone);
  for (std::size_t k = 0; k < sub.vertex.size(); ++k) local[sub.vertex[k]] = static_cast<Index>(k);
  auto in_sub = [&](Index v) { return v <= most ? local[v] : kNone; };
  for (const auto& e : edges) {
    const Index a = in_sub(e[0]), b = in_sub(e[1]);
    if (a != kNone && b != kNone) locked.push_back({std::min(a, b), std::max(a, b)});
  }
}

void put_back_into(Tin& tin, const SubTin& sub) {
  const bool keep = tin.neighbours.size() == tin.triangles.size() && sub.tin.neighbours.size() == sub.triangle.size();
  auto edge = [](const Triangle& t, Index i) { return undirected_edge_key(t[next3(i)], t[prev3(i)]); };
  // Before: the triangle outside sub across each of sub's boundary edges (sub.triangle is increasing).
  std::vector<std::pair<std::uint64_t, Index>> across;
  if (keep)
    for (const Index t : sub.triangle)
      for (Index i = 0; i < 3; ++i)
        if (const Index o = tin.neighbours[t][i];
            o != kNone && !std::binary_search(sub.triangle.begin(), sub.triangle.end(), o))
          across.push_back({edge(tin.triangles[t], i), o});
  std::sort(across.begin(), across.end());
  for (std::size_t k = 0; k < sub.triangle.size(); ++k) {
    const Triangle& t = sub.tin.triangles[k];
    tin.triangles[sub.triangle[k]] = {sub.vertex[t[0]], sub.vertex[t[1]], sub.vertex[t[2]]};
  }
  if (!keep) {
    std::vector<Triangle>().swap(tin.neighbours);
    return;
  }
  std::size_t found = 0;
  for (std::size_t k = 0; k < sub.triangle.size(); ++k) {
    const Index t = sub.triangle[k];
    for (Index i = 0; i < 3; ++i) {
      const Index n = sub.tin.neighbours[k][i];
      Index& to = tin.neighbours[t][i];
      if (n != kNone) {
        to = sub.triangle[static_cast<std::size_t>(n)];
        continue;
      }
      const std::uint64_t e = edge(tin.triangles[t], i);
      const auto it = std::lower_bound(across.begin(), across.end(), std::pair<std::uint64_t, Index>{e, kNone});
      to = kNone;
      if (it == across.end() || it->first != e) continue;  // on the whole TIN's boundary
      to = it->second;
      const Triangle& o = tin.triangles[it->second];
      for (Index j = 0; j < 3; ++j)
        if (edge(o, j) == e) tin.neighbours[it->second][j] = t;
      ++found;
    }
  }
  // Each edge across must have come back once; else (never seen) the table is built again from the triangles.
  if (found != across.size()) build_neighbours(tin, "the TIN after putting back a part of it");
}

Tin put_back(const Tin& tin, const SubTin& sub) {
  Tin out;
  out.vertices = tin.vertices;
  out.triangles = tin.triangles;
  out.crs = tin.crs;
  put_back_into(out, sub);
  return out;
}

std::vector<std::array<Index, 2>> locked_edges(const Tin& tin, const VertexTest& free) {
  std::vector<std::array<Index, 2>> edges;
  for (const Triangle& tri : tin.triangles) {
    if (free(tin.vertices[tri[0]]) && free(tin.vertices[tri[1]]) && free(tin.vertices[tri[2]])) continue;
    for (int k = 0; k < 3; ++k) edges.push_back({std::min(tri[k], tri[next3(k)]), std::max(tri[k], tri[next3(k)])});
  }
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  return edges;
}

TileShare make_share(const Tin& delaunay, const std::vector<char>& owned, const Tin& optimized,
                     const std::vector<char>& owned_optimized, const std::vector<std::uint64_t>& vid) {
  // Marks rather than a list of every corner, and every array at its final size: this runs at a tile's peak.
  std::vector<Index> local(delaunay.vertices.size(), kNone);
  std::size_t n_delaunay = 0, n_optimized = 0;
  for (const auto& [tin, keep, count] : {std::tuple{&delaunay, &owned, &n_delaunay},
                                         std::tuple{&optimized, &owned_optimized, &n_optimized}})
    for (std::size_t t = 0; t < tin->triangles.size(); ++t)
      if ((*keep)[t]) {
        ++*count;
        for (Index v : tin->triangles[t]) local[v] = 0;
      }
  std::vector<Index> used;
  used.reserve(static_cast<std::size_t>(std::count(local.begin(), local.end(), 0)));
  for (std::size_t v = 0; v < local.size(); ++v)
    if (local[v] == 0) used.push_back(static_cast<Index>(v));
  std::sort(used.begin(), used.end(), [&](Index a, Index b) { return vid[a] < vid[b]; });
  TileShare s;
  s.ids.reserve(used.size());
  s.vertices.reserve(used.size());
  for (Index v : used) {
    local[v] = static_cast<Index>(s.ids.size());
    s.ids.push_back(vid[v]);
    s.vertices.push_back(delaunay.vertices[v]);
  }
  s.delaunay.reserve(n_delaunay);
  s.optimized.reserve(n_optimized);
  for (const auto& [tin, keep, to] : {std::tuple{&delaunay, &owned, &s.delaunay},
                                      std::tuple{&optimized, &owned_optimized, &s.optimized}})
    for (std::size_t t = 0; t < tin->triangles.size(); ++t)
      if ((*keep)[t]) {
        const Triangle& tri = tin->triangles[t];
        to->push_back({local[tri[0]], local[tri[1]], local[tri[2]]});
      }
  return s;
}

PartTin part_tin(const std::vector<Vec3>& vertices, const std::vector<std::uint64_t>& ids,
                 const std::vector<Triangle>& triangles, const std::function<bool(const Triangle&)>& keep) {
  std::vector<char> kept(triangles.size());
  for (std::size_t t = 0; t < triangles.size(); ++t) kept[t] = keep(triangles[t]);
  Renumbered r = renumber(vertices.size(), triangles, kept);
  PartTin part;
  part.tin.triangles = std::move(r.triangles);
  part.ids.reserve(r.used.size());
  part.tin.vertices.reserve(r.used.size());
  for (Index v : r.used) {
    part.ids.push_back(ids[v]);
    part.tin.vertices.push_back(vertices[v]);
  }
  build_neighbours(part.tin, "contour part");
  return part;
}

}  // namespace tinopt
