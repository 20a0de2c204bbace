// JSON forms of the summaries, shared by `tinopt stats --json` and later reports.
#pragma once
#include <nlohmann/json.hpp>

#include "tin_stats.h"
#include "validate.h"

namespace tinopt {

nlohmann::json to_json(const TinStats& stats);
nlohmann::json to_json(const Validation& validation);

}  // namespace tinopt
