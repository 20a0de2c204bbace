// Parsing and checking the laszip VLR payload.
#include "io/laz/laz_vlr.h"

#include <cstring>

#include "core/error.h"

namespace tinopt::laz {
namespace {

constexpr std::size_t kFixedBytes = 34;  // the fields before the item list
constexpr std::size_t kItemBytes = 6;

template <class T>
T load(const std::uint8_t* p) {
  T v;
  std::memcpy(&v, p, sizeof v);
  return v;
}

std::string num(std::uint64_t v) { return std::to_string(v); }

// The record bytes an item type always covers; 0 for the byte items, whose size is the extra-bytes count.
std::uint16_t fixed_item_size(std::uint16_t type) {
  switch (type) {
    case kItemPoint10: return 20;
    case kItemGpsTime11: return 8;
    case kItemRgb12: return 6;
    case kItemWavePacket13: return 29;
    case kItemPoint14: return 30;
    case kItemRgb14: return 6;
    case kItemRgbNir14: return 8;
    case kItemWavePacket14: return 29;
    default: return 0;
  }
}

// The item versions each compressor's decoder implements.
bool supported(std::uint16_t compressor, const LazItem& item) {
  if (compressor == kCompressorPointwiseChunked)
    return item.version == 2 && (item.type == kItemByte || item.type == kItemPoint10 || item.type == kItemGpsTime11 ||
                                 item.type == kItemRgb12);
  return item.version == 3 && (item.type == kItemPoint14 || item.type == kItemRgb14 || item.type == kItemRgbNir14 ||
                               item.type == kItemByte14);
}

}  // namespace

std::string laz_item_name(std::uint16_t type) {
  static const char* const kNames[] = {"byte",    "short",   "int",         "long",         "float",
                                       "double",  "point10", "gpstime11",   "rgb12",        "wavepacket13",
                                       "point14", "rgb14",   "rgbnir14",    "wavepacket14", "byte14"};
  if (type < sizeof kNames / sizeof kNames[0]) return kNames[type];
  return "type " + num(type);
}

LazVlr parse_laz_vlr(const std::string& path, const std::uint8_t* data, std::size_t n, std::uint64_t file_offset,
                     std::uint16_t record_length) {
  const std::string where = path + ": laszip VLR at byte " + num(file_offset);
  if (n < kFixedBytes)
    throw Error(where + ": payload of " + num(n) + " bytes is shorter than the " + num(kFixedBytes) + " fixed bytes");
  LazVlr v;
  v.compressor = load<std::uint16_t>(data);
  v.coder = load<std::uint16_t>(data + 2);
  v.version_major = data[4];
  v.version_minor = data[5];
  v.version_revision = load<std::uint16_t>(data + 6);
  v.options = load<std::uint32_t>(data + 8);
  v.chunk_size = load<std::uint32_t>(data + 12);
  v.special_evlr_count = load<std::int64_t>(data + 16);
  v.special_evlr_offset = load<std::int64_t>(data + 24);
  const std::uint16_t count = load<std::uint16_t>(data + 32);
  if (n < kFixedBytes + kItemBytes * count)
    throw Error(where + ": payload of " + num(n) + " bytes cannot hold its " + num(count) + " items (" +
                num(kFixedBytes + kItemBytes * count) + " bytes needed)");

  switch (v.compressor) {
    case kCompressorPointwiseChunked:
    case kCompressorLayeredChunked:
      break;
    case kCompressorNone:
      throw Error(path + ": LAZ compressor 0 (none) in the laszip VLR at byte " + num(file_offset) + " is not supported");
    case kCompressorPointwise:
      throw Error(path + ": LAZ compressor 1 (point-wise, unchunked) is not supported");
    default:
      throw Error(path + ": unknown LAZ compressor " + num(v.compressor) + " (laszip VLR at byte " + num(file_offset) + ")");
  }
  if (v.coder != 0)
    throw Error(path + ": LAZ coder " + num(v.coder) + " is not supported (only 0, arithmetic; laszip VLR at byte " +
                num(file_offset) + ")");
  if (v.chunk_size == 0) throw Error(where + ": chunk size 0");
  if (count == 0) throw Error(where + ": no items");

  std::uint32_t total = 0;
  for (std::uint16_t i = 0; i < count; ++i) {
    const std::uint8_t* p = data + kFixedBytes + kItemBytes * i;
    LazItem item{load<std::uint16_t>(p), load<std::uint16_t>(p + 2), load<std::uint16_t>(p + 4)};
    const std::string name = laz_item_name(item.type);
    const std::string at = " (item " + num(i + 1u) + " of " + num(count) + " at byte " + num(file_offset + kFixedBytes + kItemBytes * i) + ")";
    if (!supported(v.compressor, item))
      throw Error(path + ": LAZ item " + (item.type <= kItemByte14 ? name + " (" : std::string("(unknown ")) + "item type " +
                  num(item.type) + " version " + num(item.version) + ") is not supported with compressor " +
                  num(v.compressor) + at);
    const std::uint16_t fixed = fixed_item_size(item.type);
    if (fixed != 0 ? item.size != fixed : item.size == 0)
      throw Error(where + ": item " + name + " has size " + num(item.size) +
                  (fixed != 0 ? ", expected " + num(fixed) : std::string()) + at);
    const std::uint16_t core = v.compressor == kCompressorPointwiseChunked ? kItemPoint10 : kItemPoint14;
    if ((i == 0) != (item.type == core))
      throw Error(where + ": " + laz_item_name(core) + " must be the first item and only the first" + at);
    total += item.size;
    v.items.push_back(item);
  }
  if (total != record_length)
    throw Error(where + ": the items cover " + num(total) + " bytes per point but the header's point record length is " +
                num(record_length) + " bytes");
  return v;
}

}  // namespace tinopt::laz
