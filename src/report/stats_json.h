// JSON forms of the summaries, shared by `tinopt stats --json` and later reports.
#pragma once
#include <nlohmann/json.hpp>

#include "crs/frame.h"
#include "optimize/optimize.h"
#include "core/tin_stats.h"
#include "core/validate.h"

namespace tinopt {

nlohmann::json to_json(const TinStats& stats);
nlohmann::json to_json(const Validation& validation);
// Areas in square metres (when the TIN's CRS is not in metres): {xy_area, surface_area, method}.
nlohmann::json to_json(const MetreAreas& areas);
nlohmann::json to_json(const EnergyTable& energies);
nlohmann::json to_json(const DihedralHistogram& histogram);
// The optimiser's report: the paper's Table 1 (energies before/after) and Table 2 (levels, swaps, time).
nlohmann::json to_json(const OptimizeReport& report);

}  // namespace tinopt
