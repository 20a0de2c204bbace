#include "core/tin.h"

#include <string>
#include <utility>

#include "core/error.h"
#include "core/fork_join.h"

namespace tinopt {

void build_neighbours(Tin& tin, const std::string& source) {
  const std::size_t nv = tin.vertices.size();
  const std::size_t nt = tin.triangles.size();
  // Half-edges grouped by origin vertex (CSR), so each twin is found by scanning one short list.
  std::vector<Index> first(nv + 1, 0);
  for (const Triangle& t : tin.triangles)
    for (Index v : t) {
      if (v < 0 || static_cast<std::size_t>(v) >= nv)
        throw Error(source + ": triangle refers to vertex " + std::to_string(v) + " of " +
                    std::to_string(nv));
      ++first[v + 1];
    }
  for (std::size_t v = 0; v < nv; ++v) first[v + 1] += first[v];
  std::vector<Index> fill(first.begin(), first.end() - 1);
  std::vector<Index> half(3 * nt);  // half-edge id = 3*t + i, its origin is triangles[t][(i+1)%3]
  for (std::size_t t = 0; t < nt; ++t)
    for (Index i = 0; i < 3; ++i) half[fill[tin.triangles[t][next3(i)]]++] = static_cast<Index>(3 * t + i);
  std::vector<Index>().swap(fill);  // before the table it would share the peak with

  auto target = [&](Index h) { return tin.triangles[h / 3][prev3(h % 3)]; };
  auto describe = [&](Index a, Index b) {
    return "edge (" + std::to_string(a) + ", " + std::to_string(b) + ")";
  };

  tin.neighbours.assign(nt, Triangle{kNone, kNone, kNone});
  // Each triangle's row from shared read-only lists: a large TIN in two halves on two threads. in_halves
  // rethrows the first half's error before the second's, so the message is the one-thread loop's.
  const bool split = worth_two_threads(nt);
  in_halves(split, [&](int part) {
    const HalfRange range = half_of(nt, part, split);
    for (std::size_t t = range.begin; t < range.end; ++t) {
      const Triangle& tri = tin.triangles[t];
      if (tri[0] == tri[1] || tri[1] == tri[2] || tri[0] == tri[2])
        throw Error(source + ": triangle " + std::to_string(t) + " repeats a vertex");
      for (Index i = 0; i < 3; ++i) {
        const Index a = tri[next3(i)], b = tri[prev3(i)];
        for (Index k = first[a]; k < first[a + 1]; ++k) {
          const Index h = half[k];
          if (h != static_cast<Index>(3 * t + i) && target(h) == b)
            throw Error(source + ": " + describe(a, b) +
                        " is used twice in the same direction (non-manifold or inconsistently oriented faces)");
        }
        Index twin = kNone;
        for (Index k = first[b]; k < first[b + 1]; ++k)
          if (target(half[k]) == a) {
            if (twin != kNone)
              throw Error(source + ": " + describe(a, b) + " is shared by more than two triangles");
            twin = half[k];
          }
        if (twin != kNone) tin.neighbours[t][i] = twin / 3;
      }
    }
  });
}

bool make_counter_clockwise(Tin& tin) {
  long double area = 0;
  for (const Triangle& t : tin.triangles) {
    const Vec3 &a = tin.vertices[t[0]], &b = tin.vertices[t[1]], &c = tin.vertices[t[2]];
    area += static_cast<long double>(b.x - a.x) * (c.y - a.y) - static_cast<long double>(b.y - a.y) * (c.x - a.x);
  }
  if (area >= 0) return false;
  // Swapping corners 1 and 2 reverses a triangle; the edges opposite them swap slots with them.
  for (std::size_t t = 0; t < tin.triangles.size(); ++t) {
    std::swap(tin.triangles[t][1], tin.triangles[t][2]);
    if (t < tin.neighbours.size()) std::swap(tin.neighbours[t][1], tin.neighbours[t][2]);
  }
  return true;
}

}  // namespace tinopt
