// Name tables: one table per enum (or per list of file formats) serves parse, to_string, the CLI's
// choices and its help, so no second list of the same names can drift from it.
#pragma once
#include <array>
#include <cstddef>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "core/error.h"

namespace tinopt {

// "a, b or c"; "a | b | c" with sep and last " | ".
inline std::string join(const std::vector<std::string>& items, std::string_view sep = ", ",
                        std::string_view last = " or ") {
  std::string s;
  for (std::size_t i = 0; i < items.size(); ++i)
    s += std::string(i == 0 ? "" : i + 1 == items.size() ? last : sep) + items[i];
  return s;
}

// A row of an enum's table: the value, its name in options and reports, and words for people.
template <class E>
struct EnumName {
  E value;
  const char* name;
  const char* words = "";  // for help and report text; empty: the name says it
};

template <class Row, std::size_t N>
struct NameTable {
  const char* what;  // what an unknown name is called in the error: "unknown WHAT 'x' (use a, b or c)"
  std::array<Row, N> rows;

  static constexpr std::size_t size() { return N; }
  // Enum tables hold rows[i].value == E(i), checked by a static_assert beside each, so lookups index.
  constexpr bool indexed() const {
    for (std::size_t i = 0; i < N; ++i)
      if (static_cast<std::size_t>(rows[i].value) != i) return false;
    return true;
  }
  template <class E>
  constexpr const Row& operator[](E value) const {
    return rows[static_cast<std::size_t>(value)];
  }
  const Row* find(std::string_view name) const {
    for (const Row& r : rows)
      if (name == r.name) return &r;
    return nullptr;
  }
  const Row& at(std::string_view name) const {
    if (const Row* r = find(name)) return *r;
    throw Error("unknown " + std::string(what) + " '" + std::string(name) + "' (use " + list() + ")");
  }
  // The names, each after `prefix` (".": as extensions).
  std::vector<std::string> names(std::string_view prefix = "") const {
    std::vector<std::string> v;
    for (const Row& r : rows) v.push_back(std::string(prefix) + r.name);
    return v;
  }
  std::string list(std::string_view sep = ", ", std::string_view last = " or ") const {
    return join(names(), sep, last);
  }
};

// name_table<EnumName<E>>("what", {{...}, ...}): the row type given, the count taken from the list.
template <class Row, std::size_t N>
constexpr NameTable<Row, N> name_table(const char* what, const Row (&rows)[N]) {
  NameTable<Row, N> t{what, {}};
  for (std::size_t i = 0; i < N; ++i) t.rows[i] = rows[i];
  return t;
}

// An enum whose header declares `constexpr const auto& names_of(E)` returning its table.
template <class E>
concept NamedEnum = std::is_enum_v<E> && requires(E e) { names_of(e).rows; };

template <NamedEnum E>
constexpr const char* to_string(E value) {
  return names_of(value)[value].name;
}
// The value called `name`; throws Error listing the names otherwise.
template <NamedEnum E>
E parse(std::string_view name) {
  return names_of(E{}).at(name).value;
}

}  // namespace tinopt
