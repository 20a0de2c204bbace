// libFuzzer target: the --crs option (the reader call is tinopt::fuzz::crs in fuzz_targets.cpp).
#include "fuzz_targets.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return tinopt::fuzz::one_input(tinopt::fuzz::crs, data, size);
}
