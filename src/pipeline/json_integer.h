// Integers from JSON files that may be corrupt (a manifest, a tile's status): nlohmann converts a float
// such as 1e94 to int by a plain cast, which is undefined, so the type and the range are checked first.
#pragma once
#include <cstdint>
#include <limits>
#include <string>

#include <nlohmann/json.hpp>

#include "core/error.h"

namespace tinopt {

// j[key] as T; throws Error naming `where` and the key when it is missing, not an integer, or out of T's range.
template <class T>
T json_integer(const nlohmann::json& j, const char* key, const std::string& where) {
  if (!j.is_object() || !j.contains(key)) throw Error(where + ": no \"" + key + "\"");
  const nlohmann::json& v = j[key];
  const std::string bad = where + ": \"" + key + "\" is not an integer in range: " + v.dump();
  if (v.is_number_unsigned()) {
    const std::uint64_t u = v.get<std::uint64_t>();
    if (u > static_cast<std::uint64_t>(std::numeric_limits<T>::max())) throw Error(bad);
    return static_cast<T>(u);
  }
  if (!v.is_number_integer()) throw Error(bad);  // floats (1e94) included
  const std::int64_t i = v.get<std::int64_t>();
  if (i < 0 ? (!std::numeric_limits<T>::is_signed || i < static_cast<std::int64_t>(std::numeric_limits<T>::min()))
            : static_cast<std::uint64_t>(i) > static_cast<std::uint64_t>(std::numeric_limits<T>::max()))
    throw Error(bad);
  return static_cast<T>(i);
}

}  // namespace tinopt
