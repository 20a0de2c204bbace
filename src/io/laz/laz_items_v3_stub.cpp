// Placeholder until the layered (compressor 3) decoder lands; part B replaces this file with laz_items_v3.cpp.
#include "io/laz/laz_items_v3.h"

#include "core/error.h"

namespace tinopt::laz {

void decode_layered_chunk(const std::string& path, const LazVlr&, const std::uint8_t*, std::size_t,
                          std::uint64_t chunk_file_offset, std::uint32_t, std::uint16_t, std::uint8_t*) {
  throw Error(path + ": byte " + std::to_string(chunk_file_offset) +
              ": LAZ compressor 3 (layered chunks, point formats 6-10) is not yet supported");
}

}  // namespace tinopt::laz
