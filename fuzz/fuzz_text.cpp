// libFuzzer target: text points (XYZ/CSV/PTS) from memory (the reader call is tinopt::fuzz::text in fuzz_targets.cpp).
#include "fuzz_targets.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return tinopt::fuzz::one_input(tinopt::fuzz::text, data, size);
}
