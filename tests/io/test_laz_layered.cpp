// Tests of the layered LAZ chunk decoder (compressor 3, point formats 6-8): the shared sample files decoded
// chunk by chunk against their uncompressed twins, and corrupt copies of them in memory.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <string>
#include <vector>

#include "core/error.h"
#include "io/laz/laz_decoder.h"
#include "io/laz/laz_items_v3.h"
#include "io/laz/laz_vlr.h"
#include "core/rng.h"

namespace {

using ::testing::HasSubstr;
using ::testing::Not;
using tinopt::laz::decode_layered_chunk;
using tinopt::laz::LazVlr;
using Bytes = std::vector<std::uint8_t>;

std::string sample(const std::string& name) { return std::string(TINOPT_SHARED_DATA_DIR) + "/las/" + name; }

#define REQUIRE_SAMPLE(path) \
  if (!std::filesystem::exists(path)) GTEST_SKIP() << path << " not present (the shared sample data)"

Bytes read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return Bytes(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

std::uint16_t u16(const Bytes& b, std::size_t at) { return static_cast<std::uint16_t>(b.at(at) | (b.at(at + 1) << 8)); }
std::uint32_t u32(const Bytes& b, std::size_t at) { return u16(b, at) | (static_cast<std::uint32_t>(u16(b, at + 2)) << 16); }
std::uint64_t u64(const Bytes& b, std::size_t at) { return u32(b, at) | (static_cast<std::uint64_t>(u32(b, at + 4)) << 32); }
void put32(Bytes& b, std::size_t at, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) b.at(at + i) = static_cast<std::uint8_t>(v >> (8 * i));
}

// The few LAS 1.4 header fields the tests need, read independently of the LAS reader.
struct LasInfo {
  std::uint32_t point_data_offset = 0;
  std::uint16_t record_length = 0;
  std::uint64_t points = 0;
  std::uint8_t format = 0;
};

LasInfo las_info(const Bytes& f) {
  LasInfo h;
  h.point_data_offset = u32(f, 96);
  h.format = f.at(104) & 0x3F;
  h.record_length = u16(f, 105);
  h.points = u64(f, 247);
  return h;
}

LazVlr laszip_vlr(const std::string& path, const Bytes& f, std::uint16_t record_length) {
  std::size_t at = u16(f, 94);
  const std::uint32_t vlrs = u32(f, 100);
  for (std::uint32_t i = 0; i < vlrs; ++i) {
    const std::uint16_t id = u16(f, at + 18), n = u16(f, at + 20);
    if (id == tinopt::laz::kLazVlrRecordId) return tinopt::laz::parse_laz_vlr(path, f.data() + at + 54, n, at + 54, record_length);
    at += 54 + n;
  }
  throw tinopt::Error(path + ": no laszip VLR");
}

// Where a chunk lies, found from its own layer sizes (independent of the chunk table decoder).
struct Chunk {
  std::size_t offset = 0, bytes = 0;
  std::uint32_t points = 0;
};

std::size_t layer_count(const LazVlr& vlr) {
  std::size_t n = 0;
  for (const auto& it : vlr.items) {
    if (it.type == tinopt::laz::kItemPoint14) n += 9;
    if (it.type == tinopt::laz::kItemRgb14) n += 1;
    if (it.type == tinopt::laz::kItemRgbNir14) n += 2;
    if (it.type == tinopt::laz::kItemByte14) n += it.size;
  }
  return n;
}

std::vector<Chunk> find_chunks(const Bytes& f, const LasInfo& h, const LazVlr& vlr) {
  std::vector<Chunk> chunks;
  const std::size_t table = u64(f, h.point_data_offset);
  const std::size_t layers = layer_count(vlr);
  std::size_t at = h.point_data_offset + 8;
  while (at < table) {
    Chunk c;
    c.offset = at;
    c.points = u32(f, at + h.record_length);
    std::size_t bytes = h.record_length + 4 + 4 * layers;
    for (std::size_t i = 0; i < layers; ++i) bytes += u32(f, at + h.record_length + 4 + 4 * i);
    c.bytes = bytes;
    chunks.push_back(c);
    at += bytes;
  }
  EXPECT_EQ(at, table) << "the chunks should end where the chunk table starts";
  return chunks;
}

struct Sample {
  std::string path;
  Bytes laz, las;
  LasInfo info;
  LazVlr vlr;
  std::vector<Chunk> chunks;
};

Sample load(const std::string& name) {
  Sample s;
  s.path = sample(name + ".laz");
  s.laz = read_file(s.path);
  s.las = read_file(sample(name + ".las"));
  s.info = las_info(s.laz);
  s.vlr = laszip_vlr(s.path, s.laz, s.info.record_length);
  s.chunks = find_chunks(s.laz, s.info, s.vlr);
  return s;
}

Bytes decode(const Sample& s, const Bytes& laz, const Chunk& c, std::uint32_t points) {
  Bytes out(std::size_t{points} * s.info.record_length);
  decode_layered_chunk(s.path, s.vlr, laz.data() + c.offset, c.bytes, c.offset, points, s.info.record_length, out.data());
  return out;
}

// Decodes every chunk and compares each record with the twin's record of the same index.
void expect_twin(const std::string& name, std::size_t expect_chunks, std::uint8_t expect_format) {
  const Sample s = load(name);
  EXPECT_EQ(s.info.format, expect_format);
  EXPECT_EQ(s.vlr.compressor, tinopt::laz::kCompressorLayeredChunked);
  EXPECT_EQ(s.chunks.size(), expect_chunks);
  const LasInfo twin = las_info(s.las);
  ASSERT_EQ(twin.record_length, s.info.record_length);
  ASSERT_EQ(twin.points, s.info.points);
  std::uint64_t index = 0;
  std::size_t bad = 0;
  for (const Chunk& c : s.chunks) {
    const Bytes out = decode(s, s.laz, c, c.points);
    for (std::uint32_t i = 0; i < c.points; ++i, ++index) {
      ASSERT_LT(index, twin.points);
      const std::uint8_t* want = s.las.data() + twin.point_data_offset + index * twin.record_length;
      if (std::memcmp(out.data() + std::size_t{i} * s.info.record_length, want, s.info.record_length) != 0 && bad++ < 5)
        ADD_FAILURE() << name << ": record " << index << " differs from the twin";
    }
  }
  EXPECT_EQ(bad, 0u);
  EXPECT_EQ(index, s.info.points);
}

TEST(LazLayered, Format6MatchesTwin) {
  REQUIRE_SAMPLE(sample("1_4_w_evlr.laz"));
  expect_twin("1_4_w_evlr", 1, 6);
}

TEST(LazLayered, Format7VariableChunksMatchTwin) {
  REQUIRE_SAMPLE(sample("simple.copc.laz"));
  expect_twin("simple.copc", 65, 7);
}

TEST(LazLayered, Format8NirAndExtraBytesMatchTwin) {
  REQUIRE_SAMPLE(sample("append-bug.laz"));
  expect_twin("append-bug", 1, 8);
}

// The same files through the whole driver (chunk table, one or two threads), record by record.
struct MemorySource : tinopt::laz::ByteSource {
  const Bytes& bytes;
  explicit MemorySource(const Bytes& b) : bytes(b) {}
  std::uint64_t size() const override { return bytes.size(); }
  void read_at(std::uint64_t offset, void* buffer, std::size_t n, const std::string& what) const override {
    if (offset > bytes.size() || n > bytes.size() - offset) throw tinopt::Error("truncated in " + what);
    std::memcpy(buffer, bytes.data() + offset, n);
  }
};

void expect_driver_twin(const std::string& name, int threads) {
  const Sample s = load(name);
  const LasInfo twin = las_info(s.las);
  const std::uint64_t evlr = u64(s.laz, 235);
  std::uint64_t seen = 0;
  std::size_t bad = 0;
  tinopt::laz::decode_laz_points(
      s.path, MemorySource(s.laz), s.vlr, s.info.point_data_offset, evlr != 0 ? evlr : s.laz.size(), s.info.points,
      s.info.record_length, threads, [&](std::uint64_t first, const std::uint8_t* records, std::size_t n) {
        EXPECT_EQ(first, seen);
        for (std::size_t i = 0; i < n; ++i) {
          const std::uint8_t* want = s.las.data() + twin.point_data_offset + (first + i) * twin.record_length;
          if (std::memcmp(records + i * s.info.record_length, want, s.info.record_length) != 0 && bad++ < 5)
            ADD_FAILURE() << name << ": record " << first + i << " differs from the twin";
        }
        seen += n;
      });
  EXPECT_EQ(seen, s.info.points);
  EXPECT_EQ(bad, 0u);
}

TEST(LazLayered, DriverMatchesTwins) {
  for (const char* name : {"1_4_w_evlr", "simple.copc", "append-bug"}) {
    if (!std::filesystem::exists(sample(std::string(name) + ".laz"))) GTEST_SKIP() << name << ".laz not present (the shared sample data)";
    for (int threads : {1, 2}) {
      SCOPED_TRACE(std::string(name) + ", threads " + std::to_string(threads));
      expect_driver_twin(name, threads);
    }
  }
}

// ---- Corrupt input: precise errors, never a read outside the chunk (ASan checks the latter) ----

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const tinopt::Error& e) {
    return e.what();
  }
  return "(no error)";
}

class LazLayeredCorrupt : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!std::filesystem::exists(sample("1_4_w_evlr.laz"))) GTEST_SKIP() << "shared sample data not present";
    s = load("1_4_w_evlr");
    ASSERT_EQ(s.chunks.size(), 1u);
    c = s.chunks[0];
    // A private copy of the chunk alone, so that ASan sees any read beyond its end.
    chunk.assign(s.laz.begin() + c.offset, s.laz.begin() + c.offset + c.bytes);
  }
  std::size_t size_field(std::size_t layer) const { return s.info.record_length + 4 + 4 * layer; }
  std::string decode_copy(std::uint32_t points) {
    return error_of([&] {
      Bytes out(std::size_t{points} * s.info.record_length);
      decode_layered_chunk(s.path, s.vlr, chunk.data(), chunk.size(), c.offset, points, s.info.record_length, out.data());
    });
  }
  Sample s;
  Chunk c;
  Bytes chunk;
};

TEST_F(LazLayeredCorrupt, IntactCopyDecodes) { EXPECT_EQ(decode_copy(c.points), "(no error)"); }

TEST_F(LazLayeredCorrupt, LayerSizePastChunk) {
  put32(chunk, size_field(1), u32(chunk, size_field(1)) + static_cast<std::uint32_t>(chunk.size()));  // the Z layer
  const std::string e = decode_copy(c.points);
  EXPECT_THAT(e, HasSubstr(s.path + ": LAZ chunk at byte " + std::to_string(c.offset)));
  EXPECT_THAT(e, HasSubstr("layer 'Z'"));
  EXPECT_THAT(e, HasSubstr("size at byte " + std::to_string(c.offset + size_field(1))));
  EXPECT_THAT(e, HasSubstr("run past the chunk's end at byte " + std::to_string(c.offset + c.bytes)));
}

TEST_F(LazLayeredCorrupt, HugeLayerSizeDoesNotWrap) {
  put32(chunk, size_field(8), 0xFFFFFFFFu);  // GPS time: a size that would wrap a 32-bit sum
  EXPECT_THAT(decode_copy(c.points), HasSubstr("layer 'GPS time' of 4294967295 bytes"));
}

TEST_F(LazLayeredCorrupt, DecoderRunsPastItsLayer) {
  // Move most of the first layer's bytes to the Z layer: the total is unchanged, the XY decoder runs dry.
  const std::uint32_t first = u32(chunk, size_field(0));
  put32(chunk, size_field(0), 8);
  put32(chunk, size_field(1), u32(chunk, size_field(1)) + first - 8);
  const std::string e = decode_copy(c.points);
  EXPECT_THAT(e, HasSubstr(s.path));
  EXPECT_THAT(e, Not(HasSubstr("(no error)")));
  // The first layer starts right after the 9 sizes; its 8 bytes end there.
  EXPECT_THAT(e, HasSubstr(std::to_string(c.offset + size_field(9) + 8)));
}

TEST_F(LazLayeredCorrupt, ChunkShorterThanItsHeader) {
  chunk.resize(s.info.record_length + 10);
  EXPECT_THAT(decode_copy(c.points), HasSubstr("it has 40 bytes, less than the 70 of its first point, point count and 9 layer sizes"));
}

TEST_F(LazLayeredCorrupt, PointCountDisagreesWithTable) {
  const std::string e = decode_copy(c.points - 1);
  EXPECT_THAT(e, HasSubstr("it says it holds 1000 points (field at byte " + std::to_string(c.offset + 30) +
                           ") but the chunk table gives 999"));
}

TEST_F(LazLayeredCorrupt, UnknownItemVersion) {
  s.vlr.items[0].version = 4;
  EXPECT_THAT(decode_copy(c.points), HasSubstr("version 4 is not supported for layered chunks (only version 3)"));
}

TEST_F(LazLayeredCorrupt, WavePacketsRefused) {
  s.vlr.items.push_back({tinopt::laz::kItemWavePacket14, 29, 3});
  EXPECT_THAT(decode_copy(c.points), HasSubstr("wave packets (point formats 9 and 10) are not supported"));
}

TEST_F(LazLayeredCorrupt, ItemSizesMustMatchRecord) {
  s.vlr.items.push_back({tinopt::laz::kItemByte14, 2, 3});
  EXPECT_THAT(decode_copy(c.points), HasSubstr("the items add up to 32 bytes but the point record length is 30"));
}

TEST_F(LazLayeredCorrupt, SinglePointIsTheRawPoint) {
  put32(chunk, s.info.record_length, 1);
  Bytes out(s.info.record_length, 0xAB);
  decode_layered_chunk(s.path, s.vlr, chunk.data(), chunk.size(), c.offset, 1, s.info.record_length, out.data());
  EXPECT_TRUE(std::equal(out.begin(), out.end(), s.las.begin() + las_info(s.las).point_data_offset));
}

// Random damage to the layers must end in a tinopt::Error or in (wrong) points, never in a crash.
TEST_F(LazLayeredCorrupt, RandomDamageNeverCrashes) {
  tinopt::Rng rng(7);
  const std::size_t header = size_field(9);
  for (int trial = 0; trial < 300; ++trial) {
    Bytes damaged = chunk;
    // One trial in three also hits the raw point, the point count or the layer sizes.
    const std::size_t from = trial % 3 == 0 ? 0 : header;
    const int flips = 1 + static_cast<int>(rng.uniform(0, 8));
    for (int k = 0; k < flips; ++k) {
      const std::size_t at = from + static_cast<std::size_t>(rng.uniform(0, static_cast<double>(damaged.size() - from)));
      damaged.at(std::min(at, damaged.size() - 1)) ^= static_cast<std::uint8_t>(1 + rng.uniform(0, 255));
    }
    Bytes out(std::size_t{c.points} * s.info.record_length);
    try {
      decode_layered_chunk(s.path, s.vlr, damaged.data(), damaged.size(), c.offset, c.points, s.info.record_length, out.data());
    } catch (const tinopt::Error& e) {
      EXPECT_THAT(std::string(e.what()), HasSubstr(s.path));
    }
  }
}

}  // namespace
