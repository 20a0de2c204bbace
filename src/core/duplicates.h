// What to do with points that share the same XY: an explicit, named policy (first/min/max/mean/error).
#pragma once
#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "core/enum_table.h"
#include "core/vec3.h"

namespace tinopt {

enum class DuplicatePolicy { First, Min, Max, Mean, Error };
inline constexpr auto kDuplicatePolicies = name_table<EnumName<DuplicatePolicy>>(
    "duplicate policy", {{DuplicatePolicy::First, "first"},
                         {DuplicatePolicy::Min, "min"},
                         {DuplicatePolicy::Max, "max"},
                         {DuplicatePolicy::Mean, "mean"},
                         {DuplicatePolicy::Error, "error"}});
static_assert(kDuplicatePolicies.indexed());
constexpr const auto& names_of(DuplicatePolicy) { return kDuplicatePolicies; }

// A point found at the XY of an earlier-inserted one: `point` duplicates `kept` (input indices).
struct DuplicatePair {
  std::size_t point;
  std::size_t kept;
};

struct MergeResult {
  std::vector<Vec3> points;                 // the distinct points, in input order of their first occurrence
  std::vector<std::int32_t> vertex_of_input;  // input point i became points[vertex_of_input[i]]; empty: i
  std::size_t merged = 0;                   // input points folded into another one
};

// Folds every duplicate into the first occurrence of its XY and sets that point's z by the policy.
// With DuplicatePolicy::Error, throws Error naming the first pair (by 1-based point number).
// Takes the points by value so that, with no duplicates, they move through without a copy.
MergeResult merge_duplicates(std::vector<Vec3> points, std::vector<DuplicatePair> pairs, DuplicatePolicy policy);

}  // namespace tinopt
