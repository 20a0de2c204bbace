// Layered chunks (compressor 3): point formats 6-8, items point14, rgb14, rgbnir14, byte14 v3 (wave packets refused).
#pragma once
#include <cstddef>
#include <cstdint>
#include <string>

#include "io/laz/laz_vlr.h"

namespace tinopt::laz {

// Decodes one layered chunk into `points` records of `record_length` bytes at `out`.
// `chunk` holds the whole chunk (`chunk_bytes` bytes, which start at byte `chunk_file_offset` of `path`), as
// delimited by the chunk table; `points` is the chunk's point count from the table or the VLR's chunk size.
// Throws tinopt::Error (path, byte offset, reason) on corrupt data; never reads outside [chunk, chunk + chunk_bytes).
void decode_layered_chunk(const std::string& path, const LazVlr& vlr, const std::uint8_t* chunk, std::size_t chunk_bytes,
                          std::uint64_t chunk_file_offset, std::uint32_t points, std::uint16_t record_length,
                          std::uint8_t* out);

}  // namespace tinopt::laz
