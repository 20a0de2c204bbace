// The `laszip encoded` VLR (user id "laszip encoded", record 22204): how the point records are compressed.
#pragma once
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace tinopt::laz {

inline constexpr const char* kLazVlrUserId = "laszip encoded";
inline constexpr std::uint16_t kLazVlrRecordId = 22204;

// Compressor ids of the VLR: how points are grouped into independently decodable chunks.
enum LazCompressor : std::uint16_t {
  kCompressorNone = 0,
  kCompressorPointwise = 1,         // one arithmetic stream for the whole file (refused)
  kCompressorPointwiseChunked = 2,  // LAS formats 0-5: items decoded point by point per chunk
  kCompressorLayeredChunked = 3,    // LAS formats 6-10: each field in its own layer per chunk
};

// Item types: each is a fixed-size part of the point record with its own decompressor.
enum LazItemType : std::uint16_t {
  kItemByte = 0,  // extra bytes (formats 0-5)
  kItemShort = 1,
  kItemInt = 2,
  kItemLong = 3,
  kItemFloat = 4,
  kItemDouble = 5,
  kItemPoint10 = 6,      // the 20-byte core of formats 0-5
  kItemGpsTime11 = 7,    // 8-byte GPS time
  kItemRgb12 = 8,        // 6-byte RGB
  kItemWavePacket13 = 9,
  kItemPoint14 = 10,     // the 30-byte core of formats 6-10
  kItemRgb14 = 11,
  kItemRgbNir14 = 12,
  kItemWavePacket14 = 13,
  kItemByte14 = 14,      // extra bytes (formats 6-10)
};

struct LazItem {
  std::uint16_t type = 0;
  std::uint16_t size = 0;  // bytes of the record this item covers
  std::uint16_t version = 0;
};

struct LazVlr {
  std::uint16_t compressor = 0;
  std::uint16_t coder = 0;  // 0: arithmetic, the only one defined
  std::uint8_t version_major = 0, version_minor = 0;
  std::uint16_t version_revision = 0;
  std::uint32_t options = 0;
  std::uint32_t chunk_size = 0;  // points per chunk; kVariableChunks: the chunk table holds each count
  std::int64_t special_evlr_count = -1;
  std::int64_t special_evlr_offset = -1;
  std::vector<LazItem> items;  // in record order

  static constexpr std::uint32_t kVariableChunks = 0xFFFFFFFFu;
  bool variable_chunks() const { return chunk_size == kVariableChunks; }
};

// Name of an item type for messages ("point10", "gpstime11", ...; "type N" when unknown).
std::string laz_item_name(std::uint16_t type);

// Parses the VLR payload `data` of `n` bytes found at byte `file_offset` of `path`, and checks that this
// decoder supports it: coder 0, compressor 2 or 3, known item types and versions, item sizes adding up to
// `record_length`. Throws tinopt::Error naming the file, the byte offset and what is wrong or unsupported.
LazVlr parse_laz_vlr(const std::string& path, const std::uint8_t* data, std::size_t n, std::uint64_t file_offset,
                     std::uint16_t record_length);

}  // namespace tinopt::laz
