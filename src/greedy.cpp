// Section 3.1: always perform the swap with the greatest energy decrease, until none decreases F.
#include <exception>
#include <queue>
#include <thread>

#include "optimize.h"
#include "regions.h"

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
  explicit Books(std::size_t edges) : stamp(edges, 0), seen(edges, 0) {}
};

// Best-first descent over `seeds` (every edge when null). With `owner`, only edges of `half` are
// considered and a swap whose new diagonal would touch the border is left in `skipped`.
void best_first(OptMesh& m, double floor, SwapCounters& counters, const std::vector<Index>* seeds,
                const std::uint8_t* owner, std::uint8_t half, std::uint32_t swap_id_base, Books& books,
                std::vector<Index>* skipped) {
  auto consider = [&](Index e) {
    const SwapEval ev = evaluate_swap(m, e);
    counters.count(ev);
    return ev.allowed() && ev.delta < 0 && !is_tie(ev, floor) ? ev.delta : 0.0;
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

  std::uint32_t swap_id = swap_id_base;
  while (!heap.empty()) {
    const Record top = heap.top();
    heap.pop();
    if (top.stamp != books.stamp[top.edge]) continue;  // superseded by a newer record
    const SwapEval ev = evaluate_swap(m, top.edge);    // same neighbourhood, so the same delta
    if (!ev.allowed() || !(ev.delta < 0) || is_tie(ev, floor)) continue;
    if (owner && (owner[ev.quad.r] != half || owner[ev.quad.s] != half)) {
      skipped->push_back(top.edge);
      continue;
    }
    apply_swap(m, top.edge, ev);
    ++counters.swaps;
    ++swap_id;
    if (counters.trace) counters.trace->push_back(ev.delta);
    for_each_affected_edge(m, ev.quad.t, ev.quad.n, [&](Index e) {
      if (books.seen[e] == swap_id || (owner && !owned_by(m, owner, half, e))) return;
      books.seen[e] = swap_id;
      ++books.stamp[e];
      if (const double d = consider(e); d < 0) heap.push({d, e, books.stamp[e]});
    });
  }
}

}  // namespace

void greedy(OptMesh& m, double floor, SwapCounters& counters, int threads) {
  Books books(m.edges());
  if (threads < 2 || m.edges() < kParallelEdges || counters.trace) {
    best_first(m, floor, counters, nullptr, nullptr, 0, 0, books, nullptr);
    return;
  }
  Split split;
  split_in_two(m, 0, split);
  SwapCounters part[2];
  std::vector<Index> skipped[2];
  std::exception_ptr failure;
  std::thread other([&] {
    try {
      best_first(m, floor, part[1], &split.edges[1], split.owner.data(), 1, 1u << 31, books, &skipped[1]);
    } catch (...) {
      failure = std::current_exception();
    }
  });
  best_first(m, floor, part[0], &split.edges[0], split.owner.data(), 0, 0, books, &skipped[0]);
  other.join();
  if (failure) std::rethrow_exception(failure);
  counters.add(part[0]);
  counters.add(part[1]);
  // What the halves could not settle: edges with an end on the border, and swaps refused because their
  // new diagonal would have touched it. Everything else already sits at a local minimum.
  std::vector<Index> rest = std::move(skipped[0]);
  rest.insert(rest.end(), skipped[1].begin(), skipped[1].end());
  for (Index e = 0; e < static_cast<Index>(m.edges()); ++e)
    if (!owned_by(m, split.owner.data(), 0, e) && !owned_by(m, split.owner.data(), 1, e)) rest.push_back(e);
  std::fill(books.seen.begin(), books.seen.end(), 0);
  best_first(m, floor, counters, &rest, nullptr, 0, 0, books, nullptr);
}

}  // namespace tinopt
