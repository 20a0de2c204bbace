// libFuzzer target: LAS header, VLRs, EVLRs, CRS records and point records (the reader call is tinopt::fuzz::las in fuzz_targets.cpp).
#include "fuzz_targets.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return tinopt::fuzz::one_input(tinopt::fuzz::las, data, size);
}
