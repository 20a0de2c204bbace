// The LAZ chunk table: where each independently decodable chunk of points starts and how many points it holds.
//
// The point data begins with a signed 64-bit offset of the table (-1: the writer could not seek back, and
// the offset is then in the last 8 bytes of the file). The table is a 32-bit version (0) and a 32-bit chunk
// count, then the per-chunk entries, arithmetic coded as differences to the previous entry: the byte count
// of each chunk, preceded by its point count when chunks vary in size (chunk size 0xFFFFFFFF, e.g. COPC).
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "io/laz/laz_decoder.h"
#include "io/laz/laz_vlr.h"

namespace tinopt::laz {

struct LazChunk {
  std::uint64_t offset = 0;        // file offset of the chunk's first byte
  std::uint64_t bytes = 0;         // compressed size
  std::uint64_t points = 0;
  std::uint64_t first_record = 0;  // index of its first point in the file
};

struct LazChunkTable {
  std::uint64_t table_offset = 0;
  std::vector<LazChunk> chunks;
};

// Reads and checks the chunk table: its offset inside the point data, chunks inside
// [point_data_offset + 8, table offset), point counts adding up to `point_count`. Throws tinopt::Error with
// the byte offset otherwise. No chunks (and nothing read) when point_count is 0.
LazChunkTable read_laz_chunk_table(const std::string& path, const ByteSource& file, const LazVlr& vlr,
                                   std::uint64_t point_data_offset, std::uint64_t points_end, std::uint64_t point_count);

}  // namespace tinopt::laz
