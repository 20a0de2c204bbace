// libFuzzer target: the --levels option (the reader call is tinopt::fuzz::levels in fuzz_targets.cpp).
#include "fuzz_targets.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return tinopt::fuzz::one_input(tinopt::fuzz::levels, data, size);
}
