// libFuzzer target: constraints.bin of a tiled job (the reader call is tinopt::fuzz::tile_constraints in fuzz_targets.cpp).
#include "fuzz_targets.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return tinopt::fuzz::one_input(tinopt::fuzz::tile_constraints, data, size);
}
