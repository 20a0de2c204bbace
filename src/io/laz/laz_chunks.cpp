// Reading and validating the LAZ chunk table.
#include "io/laz/laz_chunks.h"

#include <algorithm>
#include <cstring>

#include "core/error.h"
#include "io/laz/laz_arithmetic.h"
#include "io/laz/laz_integer.h"

namespace tinopt::laz {
namespace {

std::string num(std::uint64_t v) { return std::to_string(v); }

// Worst case of one coded 32-bit entry: a k symbol and a corrector symbol near the models' 15-bit
// precision floor plus up to 24 raw bits, well under 8 bytes; the 16 spare bytes cover the decoder's lead.
constexpr std::uint64_t kMaxEntryBytes = 8;

}  // namespace

LazChunkTable read_laz_chunk_table(const std::string& path, const ByteSource& file, const LazVlr& vlr,
                                   std::uint64_t point_data_offset, std::uint64_t points_end, std::uint64_t point_count) {
  LazChunkTable table;
  if (point_count == 0) return table;
  const std::uint64_t first_chunk = point_data_offset + 8;
  if (points_end < first_chunk || points_end > file.size())
    throw Error(path + ": byte " + num(point_data_offset) + ": the LAZ point data (" +
                num(points_end > point_data_offset ? points_end - point_data_offset : 0) +
                " bytes) cannot hold the 8-byte chunk table offset");
  std::int64_t stored = 0;
  file.read_at(point_data_offset, &stored, 8, "the LAZ chunk table offset");
  std::uint64_t field_at = point_data_offset;
  if (stored == -1) {  // written by a streaming writer: the offset follows at the very end of the file
    if (file.size() < first_chunk + 8)
      throw Error(path + ": byte " + num(point_data_offset) + ": LAZ chunk table offset is -1 but the file is too short to hold it at its end");
    field_at = file.size() - 8;
    file.read_at(field_at, &stored, 8, "the LAZ chunk table offset at the end of the file");
  }
  // The table header (8 bytes) must fit between the first chunk and the end of the point data.
  if (stored < 0 || static_cast<std::uint64_t>(stored) < first_chunk || static_cast<std::uint64_t>(stored) + 8 > points_end)
    throw Error(path + ": byte " + num(field_at) + ": LAZ chunk table offset " + std::to_string(stored) +
                " is outside the point data (bytes " + num(first_chunk) + " to " + num(points_end) + " of a " +
                num(file.size()) + "-byte file)");
  table.table_offset = static_cast<std::uint64_t>(stored);

  std::uint32_t head[2];
  file.read_at(table.table_offset, head, 8, "the LAZ chunk table header");
  const std::string at_table = path + ": byte " + num(table.table_offset) + ": LAZ chunk table";
  if (head[0] != 0) throw Error(at_table + " has version " + num(head[0]) + ", only 0 is defined");
  const std::uint32_t count = head[1];
  const bool variable = vlr.variable_chunks();
  if (!variable) {
    const std::uint64_t expected = (point_count + vlr.chunk_size - 1) / vlr.chunk_size;
    if (count != expected)
      throw Error(at_table + " lists " + num(count) + " chunks, but " + num(point_count) + " points in chunks of " +
                  num(vlr.chunk_size) + " make " + num(expected));
  } else if (count == 0 || count > point_count) {
    throw Error(at_table + " lists " + num(count) + " chunks for " + num(point_count) + " points");
  }

  // The coded entries: read no more than they can possibly take, so a bogus count cannot make us read the file.
  const std::uint64_t coded_at = table.table_offset + 8;
  const std::uint64_t room = points_end - coded_at;
  const std::uint64_t want = std::min<std::uint64_t>(room, 16 + kMaxEntryBytes * (variable ? 2 : 1) * count);
  std::vector<std::uint8_t> coded(static_cast<std::size_t>(want));
  file.read_at(coded_at, coded.data(), coded.size(), "the LAZ chunk table");
  ArithmeticDecoder dec(coded.data(), coded.data() + coded.size(), coded_at, path);
  IntegerDecompressor ic(32, 2);
  ic.init();

  table.chunks.resize(count);
  std::uint32_t prev_points = 0, prev_bytes = 0;
  std::uint64_t pos = first_chunk, record = 0;
  for (std::uint32_t i = 0; i < count; ++i) {
    LazChunk& c = table.chunks[i];
    if (variable) {
      prev_points = static_cast<std::uint32_t>(ic.decompress(dec, static_cast<std::int32_t>(prev_points), 0));
      c.points = prev_points;
    } else {
      c.points = std::min<std::uint64_t>(vlr.chunk_size, point_count - record);
    }
    prev_bytes = static_cast<std::uint32_t>(ic.decompress(dec, static_cast<std::int32_t>(prev_bytes), 1));
    c.bytes = prev_bytes;
    c.offset = pos;
    c.first_record = record;
    if (c.bytes > table.table_offset - pos)
      throw Error(path + ": byte " + num(pos) + ": LAZ chunk " + num(i + 1u) + " of " + num(count) + " (" + num(c.bytes) +
                  " bytes per the chunk table at byte " + num(table.table_offset) + ") runs past the chunk table");
    pos += c.bytes;
    record += c.points;
    if (record > point_count) break;  // reported below, with the total
  }
  if (record != point_count) {
    std::uint64_t listed = 0;
    for (const LazChunk& c : table.chunks) listed += c.points;
    throw Error(at_table + " lists " + num(listed) + " points in " + num(count) + " chunks, but the header says " +
                num(point_count) + " points");
  }
  return table;
}

}  // namespace tinopt::laz
