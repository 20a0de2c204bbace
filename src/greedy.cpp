// Section 3.1: always perform the swap with the greatest energy decrease, until none decreases F.
#include <queue>

#include "optimize.h"

namespace tinopt {

double tie_floor(const OptMesh& m) {
  const double f = cached_energy(m);
  const double edges = static_cast<double>(std::max<std::size_t>(m.edges(), 1));
  return 1e-12 * f / edges;
}

void greedy(OptMesh& m, double floor, SwapCounters& counters) {
  struct Record {
    double delta;
    Index edge;
    std::uint32_t stamp;
    bool operator<(const Record& o) const {  // std::priority_queue is a max-heap: invert for the most negative
      return delta != o.delta ? delta > o.delta : edge > o.edge;
    }
  };
  std::vector<std::uint32_t> stamp(m.edges(), 0);
  std::vector<Record> initial;
  auto consider = [&](Index e) {
    const SwapEval ev = evaluate_swap(m, e);
    counters.count(ev);
    return ev.allowed() && ev.delta < 0 && !is_tie(ev, floor) ? ev.delta : 0.0;
  };
  for (Index e = 0; e < static_cast<Index>(m.edges()); ++e)
    if (const double d = consider(e); d < 0) initial.push_back({d, e, 0});
  std::priority_queue<Record> heap(std::less<Record>{}, std::move(initial));

  std::vector<std::size_t> seen(m.edges(), 0);  // last swap that refreshed each edge: once per swap
  while (!heap.empty()) {
    const Record top = heap.top();
    heap.pop();
    if (top.stamp != stamp[top.edge]) continue;  // superseded by a newer record
    const SwapEval ev = evaluate_swap(m, top.edge);  // same neighbourhood, so the same delta
    if (!ev.allowed() || !(ev.delta < 0) || is_tie(ev, floor)) continue;
    apply_swap(m, top.edge, ev);
    ++counters.swaps;
    if (counters.trace) counters.trace->push_back(ev.delta);
    for_each_affected_edge(m, ev.quad.t, ev.quad.n, [&](Index e) {
      if (seen[e] == counters.swaps) return;
      seen[e] = counters.swaps;
      ++stamp[e];
      if (const double d = consider(e); d < 0) heap.push({d, e, stamp[e]});
    });
  }
}

}  // namespace tinopt
