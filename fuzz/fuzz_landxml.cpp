// libFuzzer target: LandXML TIN surfaces (the reader call is tinopt::fuzz::landxml in fuzz_targets.cpp).
#include "fuzz_targets.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return tinopt::fuzz::one_input(tinopt::fuzz::landxml, data, size);
}
