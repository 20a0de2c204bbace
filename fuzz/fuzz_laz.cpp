// libFuzzer target: LAZ: laszip VLR, chunk table and point decoders, through the LAS reader (the reader call is tinopt::fuzz::laz in fuzz_targets.cpp).
#include "fuzz_targets.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return tinopt::fuzz::one_input(tinopt::fuzz::laz, data, size);
}
