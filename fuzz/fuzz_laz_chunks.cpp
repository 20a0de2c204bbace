// libFuzzer target: LAZ decoder alone, from memory: laszip VLR, chunk table and point decoders without the LAS header (tinopt::fuzz::laz_chunks).
#include "fuzz_targets.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return tinopt::fuzz::one_input(tinopt::fuzz::laz_chunks, data, size);
}
