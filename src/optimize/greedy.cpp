// Section 3.1: always perform the swap with the greatest energy decrease, until none decreases F.
#include <algorithm>
#include <queue>

#include "optimize/optimize.h"
#include "optimize/regions.h"
#include "core/fork_join.h"

namespace tinopt {

double tie_floor(const OptMesh& m) {
  const double f = cached_energy(m);
  const double edges = static_cast<double>(std::max<std::size_t>(m.edges(), 1));
  return 1e-12 * f / edges;
}

namespace {

struct Record {
  double delta;
  Index edge;
  std::uint32_t stamp;
  bool operator<(const Record& o) const {  // std::priority_queue is a max-heap: invert for the most negative
    return delta != o.delta ? delta > o.delta : edge > o.edge;
  }
};

// Per-edge bookkeeping shared by the passes (each pass touches only the edges it owns).
struct Books {
  std::vector<std::uint32_t> stamp;  // bumped whenever an edge's evaluation may have changed
  std::vector<std::uint32_t> seen;   // id of the last swap that refreshed the edge: once per swap
  // The last evaluation was refused by a rule of the quad alone (reads_only_the_quad): until a swap
  // changes that quad, a swap nearby needs no new evaluation (11 % of them on the 2 M-triangle road).
  std::vector<std::uint8_t> by_quad;
  explicit Books(std::size_t edges) : stamp(edges, 0), seen(edges, 0), by_quad(edges, 0) {}
};

// Best-first descent over `seeds` (every edge when null). With `owner`, only edges of `half` are
// considered, and a swap whose new diagonal would touch the border is left in `left`.
void best_first(OptMesh& m, double floor, SwapCounters& counters, const std::vector<Index>* seeds,
                const std::uint8_t* owner, std::uint8_t half, Books& books, std::vector<Index>* left) {
  // One evaluation buffer for the pass: a fresh 200-byte SwapEval per evaluation is zero-filled each time.
  SwapEval scratch, ev;
  auto consider = [&](Index e) {
    evaluate_swap(m, e, scratch);
    counters.count(scratch);
    books.by_quad[e] = reads_only_the_quad(scratch.rejection);
    return scratch.allowed() && scratch.delta < 0 && !is_tie(scratch, floor) ? scratch.delta : 0.0;
  };
  std::vector<Record> initial;
  auto seed = [&](Index e) {
    if (const double d = consider(e); d < 0) initial.push_back({d, e, books.stamp[e]});
  };
  if (seeds)
    for (Index e : *seeds) seed(e);
  else
    for (Index e = 0; e < static_cast<Index>(m.edges()); ++e) seed(e);
  std::priority_queue<Record> heap(std::less<Record>{}, std::move(initial));

  std::uint32_t swap_id = 0;  // books.seen is reset before each pass, and the calls of a pass share no edge
  while (!heap.empty()) {
    const Record top = heap.top();
    heap.pop();
    if (top.stamp != books.stamp[top.edge]) continue;  // superseded by a newer record
    evaluate_swap(m, top.edge, ev);  // same neighbourhood, so the same delta
    if (!ev.allowed() || !(ev.delta < 0) || is_tie(ev, floor)) continue;
    if (owner && (owner[ev.quad.r] != half || owner[ev.quad.s] != half)) {
      left->push_back(top.edge);
      continue;
    }
    apply_swap(m, top.edge, ev);
    ++counters.swaps;
    ++swap_id;
    if (counters.trace) counters.trace->push_back(ev.delta);
    for_each_affected_edge(m, ev.quad.t, ev.quad.n, [&](Index e, bool quad_changed) {
      if (owner && !owned_by(m, owner, half, e)) return;
      // Not marked seen: the same edge may come again in this swap with its quad changed.
      if (books.seen[e] == swap_id || (!quad_changed && books.by_quad[e])) return;
      books.seen[e] = swap_id;
      ++books.stamp[e];
      if (const double d = consider(e); d < 0) heap.push({d, e, books.stamp[e]});
    });
  }
}

void sort_unique(std::vector<Index>& v) {
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
}

}  // namespace

void greedy(OptMesh& m, double floor, SwapCounters& counters, int threads) {
  Books books(m.edges());
  if (threads < 2 || m.edges() < kParallelEdges || counters.trace) {
    best_first(m, floor, counters, nullptr, nullptr, 0, books, nullptr);
    return;
  }
  // Best-first jumps all over the mesh and every jump misses the caches, so each thread descends tile
  // by tile (about 4 k triangles, more above 1 M, in Hilbert order): tiles share nothing, so neither the
  // order they are done in nor the timing changes the result.
  //
  // The tiles' borders (8 % of the edges) then go to two halves, one a thread, cut elsewhere along the
  // curve: shifted tiles would not do, as most of a tile's border faces tiles far along the curve, and
  // those stay apart. Each half descends best-first over its part of the borders as a whole: in runs of
  // 2048 nearby edges it was faster, but cut a crease of the town of roofs that the whole order keeps.
  // One thread settles the little that lies on the halves' border. On a 2 M-triangle road this cut the
  // time after the tiles from 0.50 s on one thread to 0.33 s.
  const std::size_t nt = m.tin->triangles.size();
  std::vector<Index> rest;
  for (int pass = 0; pass < 2; ++pass) {
    Tiles tiles;
    if (pass == 0)
      split_in_tiles(m, std::clamp<std::size_t>(nt / 4096, 1, kTileBorder - 1), 0, tiles);
    else
      split_in_tiles(m, 2, nt / 4, tiles, &rest);
    SwapCounters part[2];
    std::vector<Index> left[2];
    in_halves(true, [&](int k) {
      for (std::size_t tile = k; tile < tiles.edges.size(); tile += 2)
        best_first(m, floor, part[k], &tiles.edges[tile], tiles.owner.data(), static_cast<std::uint8_t>(tile), books,
                   &left[k]);
    });
    counters.add(part[0]);
    counters.add(part[1]);
    // For the next pass: what the tiles left, and every edge on their borders (the tiles' swaps may have
    // changed it); everything else sits at a local minimum.
    std::vector<Index> next = std::move(left[0]);
    next.insert(next.end(), left[1].begin(), left[1].end());
    for (Index e = 0; e < static_cast<Index>(m.edges()); ++e)
      if (edge_tile(m, tiles.owner.data(), e) == kTileBorder) next.push_back(e);
    sort_unique(next);
    rest = std::move(next);
    std::fill(books.seen.begin(), books.seen.end(), 0);
  }
  best_first(m, floor, counters, &rest, nullptr, 0, books, nullptr);
}

}  // namespace tinopt
