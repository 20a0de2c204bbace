#include "core/duplicates.h"

#include <algorithm>
#include <cstdio>
#include <limits>

#include "core/error.h"

namespace tinopt {

MergeResult merge_duplicates(std::vector<Vec3> points, std::vector<DuplicatePair> pairs, DuplicatePolicy policy) {
  MergeResult out;
  if (pairs.empty()) {  // the common case: nothing to fold, nothing to allocate
    out.points = std::move(points);
    return out;
  }
  const std::size_t n = points.size();
  constexpr std::size_t kSelf = std::numeric_limits<std::size_t>::max();
  // Each point's group leader: the earliest input index with its XY (pairs name whichever came first in
  // insertion order, which need not be input order).
  std::vector<std::size_t> leader(n, kSelf);
  std::vector<std::vector<std::size_t>> groups;
  {
    std::sort(pairs.begin(), pairs.end(), [](const DuplicatePair& a, const DuplicatePair& b) {
      return a.kept != b.kept ? a.kept < b.kept : a.point < b.point;
    });
    for (std::size_t i = 0; i < pairs.size();) {
      std::vector<std::size_t> g{pairs[i].kept};
      const std::size_t kept = pairs[i].kept;
      for (; i < pairs.size() && pairs[i].kept == kept; ++i) g.push_back(pairs[i].point);
      std::sort(g.begin(), g.end());
      for (std::size_t k = 1; k < g.size(); ++k) leader[g[k]] = g[0];
      groups.push_back(std::move(g));
    }
    if (policy == DuplicatePolicy::Error) {
      // Name the earliest duplicate in input order, so the message does not depend on insertion order.
      const auto& g = *std::min_element(groups.begin(), groups.end(),
                                        [](const auto& a, const auto& b) { return a[1] < b[1]; });
      char xy[96];
      std::snprintf(xy, sizeof xy, "(%.17g, %.17g)", points[g[0]].x, points[g[0]].y);
      throw Error("points " + std::to_string(g[0] + 1) + " and " + std::to_string(g[1] + 1) + " have the same XY " +
                  xy + " (" + std::to_string(pairs.size()) +
                  " duplicates in all; --duplicates first|min|max|mean merges them)");
    }
  }

  out.points.reserve(n - pairs.size());
  out.vertex_of_input.resize(n);
  for (std::size_t i = 0; i < n; ++i)
    if (leader[i] == kSelf) {
      out.vertex_of_input[i] = static_cast<std::int32_t>(out.points.size());
      out.points.push_back(points[i]);
    } else {
      out.vertex_of_input[i] = out.vertex_of_input[leader[i]];  // leader[i] < i, already numbered
    }
  out.merged = pairs.size();
  if (policy == DuplicatePolicy::First) return out;

  for (const auto& g : groups) {
    double z = points[g[0]].z;
    if (policy == DuplicatePolicy::Mean) {
      long double sum = 0;  // long double: a group of many UTM-scale heights must not lose digits
      for (std::size_t i : g) sum += points[i].z;
      z = static_cast<double>(sum / static_cast<long double>(g.size()));
    } else {
      for (std::size_t i : g)
        z = policy == DuplicatePolicy::Min ? std::min(z, points[i].z) : std::max(z, points[i].z);
    }
    out.points[out.vertex_of_input[g[0]]].z = z;
  }
  return out;
}

}  // namespace tinopt
