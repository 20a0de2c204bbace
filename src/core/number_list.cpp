#include "core/number_list.h"

#include <charconv>
#include <cmath>
#include <cstdio>

#include "core/error.h"

namespace tinopt {
namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

// Splits at commas and hands each trimmed item to `parse`, which returns false when the item is not valid.
template <class T, class Parse>
std::vector<T> parse_list(std::string_view text, const std::string& option, std::size_t count, const std::string& want,
                          const char* what, Parse parse) {
  const std::string head = option + " '" + printable(text) + "': ";
  const std::string expected = count ? "expected " + std::to_string(count) + " " + what + "s" + (want.empty() ? "" : " " + want)
                                     : "expected a list like " + (want.empty() ? std::string("1,2") : want);
  std::vector<T> out;
  if (trim(text).empty()) throw Error(head + expected);
  for (std::size_t start = 0;;) {
    const std::size_t comma = text.find(',', start);
    const std::string_view item = trim(text.substr(start, comma == std::string_view::npos ? text.npos : comma - start));
    T value{};
    if (item.empty() || !parse(item, value))
      throw Error(head + "'" + printable(item) + "' is not a " + what + (item.empty() ? "; " + expected : ""));
    out.push_back(value);
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  if (count && out.size() != count) throw Error(head + expected);
  return out;
}

}  // namespace

std::vector<double> parse_number_list(std::string_view text, const std::string& option, std::size_t count,
                                      const std::string& want) {
  return parse_list<double>(text, option, count, want, "number", [](std::string_view item, double& v) {
    if (item.size() > 1 && item[0] == '+' && item[1] != '-') item.remove_prefix(1);  // from_chars rejects '+'
    const auto [ptr, ec] = std::from_chars(item.data(), item.data() + item.size(), v);
    return ec == std::errc() && ptr == item.data() + item.size() && std::isfinite(v);
  });
}

std::vector<long long> parse_integer_list(std::string_view text, const std::string& option, long long lo, long long hi,
                                          std::size_t count, const std::string& want) {
  const std::string what = "whole number from " + std::to_string(lo) + " to " + std::to_string(hi);
  return parse_list<long long>(text, option, count, want, what.c_str(), [&](std::string_view item, long long& v) {
    const auto [ptr, ec] = std::from_chars(item.data(), item.data() + item.size(), v);
    return ec == std::errc() && ptr == item.data() + item.size() && v >= lo && v <= hi;
  });
}

std::string format_number(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.10g", v);
  return text;
}

std::string printable(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (unsigned char c : text) out += (c >= 32 && c < 127) ? static_cast<char>(c) : '?';
  return out;
}

}  // namespace tinopt
