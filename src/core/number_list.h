// Comma-separated numbers as options take them ("2,9", "xmin,ymin,xmax,ymax", "100,101.5"): one parser,
// one kind of error message for every option.
#pragma once
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace tinopt {

// The finite numbers of a list such as " 1.5, +2 ,3e2"; blanks around items are allowed, nothing else.
// `option` names the option for the error ("--levels"), `want` says what is expected ("xmin,ymin,xmax,ymax"),
// and `count` is the number of items required (0: any number, at least one).
// Throws Error: "--window '0,0,1': expected 4 numbers xmin,ymin,xmax,ymax" or "--levels '1,x': 'x' is not a number".
std::vector<double> parse_number_list(std::string_view text, const std::string& option, std::size_t count = 0,
                                      const std::string& want = "");

// Whole numbers in [lo, hi], same rules ("--classes '2,x': 'x' is not a whole number from 0 to 255").
std::vector<long long> parse_integer_list(std::string_view text, const std::string& option, long long lo, long long hi,
                                          std::size_t count = 0, const std::string& want = "");

// A number as messages show it: up to 10 significant digits, no trailing zeros ("%.10g").
std::string format_number(double v);

// Control characters and bytes outside ASCII replaced by '?', so that text from a file or an option keeps an
// error message on one readable line.
std::string printable(std::string_view text);

}  // namespace tinopt
