// The one exception type tinopt throws for bad input or failed I/O; the CLI prints what() on one line.
#pragma once
#include <stdexcept>
#include <string>

namespace tinopt {

struct Error : std::runtime_error {
  using std::runtime_error::runtime_error;
};

}  // namespace tinopt
