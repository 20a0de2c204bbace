// Tests of the LAZ decoder (container, arithmetic coder, point-wise items v2, driver): the shared samples
// against their uncompressed twins, read_las_points on LAZ against LAS, multi-chunk files built in memory
// (1 and 2 threads), hand-made coder streams, and one test per kind of corruption.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "core/error.h"
#include "io/laz/laz_arithmetic.h"
#include "io/laz/laz_chunks.h"
#include "io/laz/laz_decoder.h"
#include "io/laz/laz_integer.h"
#include "io/laz/laz_vlr.h"
#include "io/las_reader.h"
#include "io/laz_test_encoder.h"
#include "io/laz_test_files.h"
#include "test_util.h"

namespace {

using ::testing::HasSubstr;
using tinopt::laz::ArithmeticDecoder;
using tinopt::laz::ArithmeticEncoder;
using tinopt::laz::BitModel;
using tinopt::laz::IntegerDecompressor;
using tinopt::laz::IntegerEncoder;
using tinopt::laz::SymbolModel;
using tinopt::laz::test::Bytes;
using tinopt::laz::test::get;
using tinopt::laz::test::LazSample;
using tinopt::laz::test::MemorySource;
using tinopt::laz::test::set;

std::string sample(const std::string& name) { return std::string(TINOPT_SHARED_DATA_DIR) + "/las/" + name; }

#define REQUIRE_SAMPLE(path) \
  if (!std::filesystem::exists(path)) GTEST_SKIP() << path << " not present (the shared LAZ samples)"

struct Decoded {
  Bytes records;
  std::vector<std::uint64_t> firsts;  // first_record of each sink call, in call order
  std::string error;                  // what() when decoding threw tinopt::Error
};

// Decodes the LAZ file in `f` (as parsed for `s`, but with f's own VLR and layout).
Decoded decode(const LazSample& s, const Bytes& f, int threads = 1) {
  Decoded d;
  try {
    const tinopt::laz::test::LasLayout l = tinopt::laz::test::las_layout(f);
    const MemorySource src(f, s.path);
    tinopt::laz::decode_laz_points(s.path, src, s.parse_vlr(f), l.point_data_offset, l.points_end, l.points,
                                   l.record_length, threads, [&](std::uint64_t first, const std::uint8_t* r, std::size_t n) {
                                     EXPECT_EQ(first * l.record_length, d.records.size()) << "chunks out of order";
                                     d.firsts.push_back(first);
                                     d.records.insert(d.records.end(), r, r + n * l.record_length);
                                   });
  } catch (const tinopt::Error& e) {
    d.error = e.what();
  }
  return d;
}

// The twin's point records, read straight from its header fields.
Bytes twin_records(const std::string& las_path) {
  const Bytes f = tinopt::laz::test::load(las_path);
  const tinopt::laz::test::LasLayout l = tinopt::laz::test::las_layout(f);
  const auto begin = f.begin() + l.point_data_offset;
  return Bytes(begin, begin + static_cast<std::ptrdiff_t>(l.points * l.record_length));
}

// Index of the first record that differs, or -1.
long first_difference(const Bytes& a, const Bytes& b, std::size_t record_length) {
  const std::size_t n = std::min(a.size(), b.size()) / record_length;
  for (std::size_t i = 0; i < n; ++i)
    if (std::memcmp(a.data() + i * record_length, b.data() + i * record_length, record_length) != 0)
      return static_cast<long>(i);
  return a.size() == b.size() ? -1 : static_cast<long>(n);
}

LazSample load_sample(const std::string& name) {
  const std::string path = sample(name);
  return tinopt::laz::test::lazsample(path, tinopt::laz::test::load(path));
}

// ---- The samples against their twins ----

class LazTwin : public ::testing::TestWithParam<const char*> {};

TEST_P(LazTwin, EveryRecordMatchesTheTwin) {
  const std::string name = GetParam();
  REQUIRE_SAMPLE(sample(name + ".laz"));
  const LazSample s = load_sample(name + ".laz");
  const Bytes twin = twin_records(sample(name + ".las"));
  const Decoded d = decode(s, s.file);
  ASSERT_EQ(d.error, "");
  EXPECT_EQ(d.records.size(), s.layout.points * s.layout.record_length);
  EXPECT_EQ(first_difference(d.records, twin, s.layout.record_length), -1);
  EXPECT_EQ(d.firsts.front(), 0u);
}

TEST_P(LazTwin, ReadLasPointsOnLazEqualsLas) {
  const std::string name = GetParam();
  REQUIRE_SAMPLE(sample(name + ".laz"));
  for (const std::vector<int>& classes : {std::vector<int>{}, std::vector<int>{2}}) {
    SCOPED_TRACE(classes.empty() ? "all classes" : "--classes 2");
    tinopt::LasReadOptions options;
    options.classes = classes;
    tinopt::LasReadStats zs, ls;
    const tinopt::PointCloud z = tinopt::read_las_points(sample(name + ".laz"), options, &zs);
    const tinopt::PointCloud l = tinopt::read_las_points(sample(name + ".las"), options, &ls);
    ASSERT_EQ(z.points.size(), l.points.size());
    if (classes.empty()) {
      EXPECT_EQ(z.points.size() + zs.dropped_noise + zs.dropped_withheld, zs.records);
    }
    for (std::size_t i = 0; i < z.points.size(); ++i)
      ASSERT_TRUE(z.points[i].x == l.points[i].x && z.points[i].y == l.points[i].y && z.points[i].z == l.points[i].z)
          << "point " << i;
    EXPECT_EQ(z.crs, l.crs);
    EXPECT_EQ(zs.records, ls.records);
    EXPECT_EQ(zs.points, ls.points);
    EXPECT_EQ(zs.dropped_class, ls.dropped_class);
    EXPECT_EQ(zs.dropped_noise, ls.dropped_noise);
    EXPECT_EQ(zs.dropped_withheld, ls.dropped_withheld);
    EXPECT_EQ(zs.dropped_returns, ls.dropped_returns);
    EXPECT_EQ(zs.warnings, ls.warnings);
    EXPECT_TRUE(zs.header.compressed);
    EXPECT_EQ(zs.header.point_format, ls.header.point_format);
  }
}

// What a user sees: `tinopt triangulate X.laz` writes the same TIN, byte for byte, as on the twin X.las.
TEST_P(LazTwin, TriangulateCommandGivesTheTwinsTin) {
  const std::string name = GetParam();
  REQUIRE_SAMPLE(sample(name + ".laz"));
  tinopt::test::TempDir tmp;
  for (const char* ext : {".laz", ".las"}) {
    const auto r = tinopt::test::run_tinopt("triangulate -q '" + sample(name + ext) + "' -o '" + (tmp / (std::string("tin") + ext + ".ply")) + "'", tmp);
    ASSERT_EQ(r.status, 0) << r.err;
  }
  const std::string laz = tinopt::test::read_file(tmp / "tin.laz.ply"), las = tinopt::test::read_file(tmp / "tin.las.ply");
  EXPECT_GT(laz.size(), 1000u);
  EXPECT_TRUE(laz == las) << name << ": the TINs differ";
}

INSTANTIATE_TEST_SUITE_P(Samples, LazTwin,
                         ::testing::Values("simple", "plane", "extra", "1_4_w_evlr", "simple.copc", "append-bug"),
                         [](const auto& info) {
                           std::string n = info.param;
                           for (char& c : n)
                             if (c == '.' || c == '-') c = '_';
                           return n;
                         });

TEST(LazSamples, SimpleClassFilterKeepsTheGroundPoints) {
  REQUIRE_SAMPLE(sample("simple.laz"));
  tinopt::LasReadOptions ground;
  ground.classes = {2};
  tinopt::LasReadStats stats;
  const tinopt::PointCloud c = tinopt::read_las_points(sample("simple.laz"), ground, &stats);
  EXPECT_EQ(c.points.size(), 276u);  // the README's count of class 2 in simple.las
  EXPECT_EQ(stats.dropped_class, 789u);
}

// ---- Multi-chunk files built from a one-chunk sample ----

// `copies` copies of the sample's chunk, each a full chunk, with a chunk table to match.
Bytes repeated(const LazSample& s, int copies, bool variable = false) {
  const Bytes chunk = tinopt::laz::test::only_chunk(s);
  const std::uint32_t n = static_cast<std::uint32_t>(s.layout.points);
  const std::vector<Bytes> chunks(copies, chunk);
  const std::vector<std::uint32_t> bytes(copies, static_cast<std::uint32_t>(chunk.size()));
  const std::vector<std::uint32_t> points(variable ? copies : 0, n);
  return tinopt::laz::test::rebuild(s, chunks, variable ? 0xFFFFFFFFu : n, n * copies,
                                    tinopt::laz::encode_chunk_table(bytes, points));
}

Bytes repeat_records(const Bytes& r, int copies) {
  Bytes out;
  for (int i = 0; i < copies; ++i) out.insert(out.end(), r.begin(), r.end());
  return out;
}

TEST(LazChunks, SevenChunksOnOneAndTwoThreadsMatchTheTwin) {
  REQUIRE_SAMPLE(sample("simple.laz"));
  const LazSample s = load_sample("simple.laz");
  const Bytes expected = repeat_records(twin_records(sample("simple.las")), 7);
  for (bool variable : {false, true}) {
    SCOPED_TRACE(variable ? "variable-size chunks" : "fixed-size chunks");
    const Bytes f = repeated(s, 7, variable);
    const Decoded one = decode(s, f, 1), two = decode(s, f, 2);
    ASSERT_EQ(one.error, "");
    ASSERT_EQ(two.error, "");
    EXPECT_EQ(first_difference(one.records, expected, 34), -1);
    EXPECT_EQ(one.records, two.records);
    const std::vector<std::uint64_t> firsts = {0, 1065, 2130, 3195, 4260, 5325, 6390};
    EXPECT_EQ(one.firsts, firsts);
    EXPECT_EQ(two.firsts, firsts);
  }
}

TEST(LazChunks, ReadLasPointsOnAMultiChunkFile) {
  REQUIRE_SAMPLE(sample("simple.laz"));
  const LazSample s = load_sample("simple.laz");
  tinopt::test::TempDir tmp;
  const std::string path = tmp / "five.laz";
  const Bytes f = repeated(s, 5);
  tinopt::test::write_file(path, std::string(f.begin(), f.end()));
  const tinopt::PointCloud z = tinopt::read_las_points(path);
  const tinopt::PointCloud l = tinopt::read_las_points(sample("simple.las"));
  ASSERT_EQ(z.points.size(), 5 * l.points.size());
  for (std::size_t i = 0; i < z.points.size(); ++i) {
    const tinopt::Vec3& a = z.points[i];
    const tinopt::Vec3& b = l.points[i % l.points.size()];
    ASSERT_TRUE(a.x == b.x && a.y == b.y && a.z == b.z) << "point " << i;
  }
}

TEST(LazChunks, TableOffsetMinusOneMeansTheLastEightBytes) {
  REQUIRE_SAMPLE(sample("simple.laz"));
  const LazSample s = load_sample("simple.laz");
  Bytes f = s.file;
  set<std::int64_t>(f, s.layout.point_data_offset, -1);
  f.resize(f.size() + 8);
  set<std::uint64_t>(f, f.size() - 8, s.table_offset);
  const Decoded d = decode(s, f);
  ASSERT_EQ(d.error, "");
  EXPECT_EQ(d.records, twin_records(sample("simple.las")));
}

// ---- Corruption: each a precise error, never a crash ----

class LazCorrupt : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!std::filesystem::exists(sample("simple.laz"))) GTEST_SKIP() << "the shared LAZ samples are not present";
    s = load_sample("simple.laz");
    pointer_at = s.layout.point_data_offset;
  }
  std::string error_of(const Bytes& f) { return decode(s, f).error; }
  LazSample s;
  std::size_t pointer_at = 0;
};

TEST_F(LazCorrupt, IntactCopyDecodes) { EXPECT_EQ(error_of(s.file), ""); }

TEST_F(LazCorrupt, TruncatedFileLosesTheChunkTable) {
  Bytes f = s.file;
  f.resize(s.table_offset - 100);  // cuts into the chunk, and the table is gone
  EXPECT_THAT(error_of(f), HasSubstr(": byte " + std::to_string(pointer_at) + ": LAZ chunk table offset " +
                                     std::to_string(s.table_offset) + " is outside the point data"));
}

TEST_F(LazCorrupt, ChunkTableOffsetOutsideTheFile) {
  Bytes f = s.file;
  set<std::uint64_t>(f, pointer_at, f.size() + 1000);
  EXPECT_THAT(error_of(f), HasSubstr("LAZ chunk table offset " + std::to_string(f.size() + 1000) + " is outside the point data"));
  set<std::uint64_t>(f, pointer_at, 10);  // before the first chunk
  EXPECT_THAT(error_of(f), HasSubstr("LAZ chunk table offset 10 is outside"));
}

TEST_F(LazCorrupt, ChunkTableCountDisagreesWithThePointCount) {
  Bytes f = s.file;
  set<std::uint32_t>(f, s.table_offset + 4, 2);
  EXPECT_EQ(error_of(f), s.path + ": byte " + std::to_string(s.table_offset) +
                             ": LAZ chunk table lists 2 chunks, but 1065 points in chunks of 50000 make 1");
  f = s.file;
  set<std::uint32_t>(f, s.table_offset, 7);
  EXPECT_THAT(error_of(f), HasSubstr("LAZ chunk table has version 7"));
}

TEST_F(LazCorrupt, VariableChunkPointsDisagreeWithTheHeader) {
  const Bytes chunk = tinopt::laz::test::only_chunk(s);
  const Bytes table = tinopt::laz::encode_chunk_table({static_cast<std::uint32_t>(chunk.size())}, {1000});
  const Bytes f = tinopt::laz::test::rebuild(s, {chunk}, 0xFFFFFFFFu, 1065, table);
  EXPECT_THAT(error_of(f), HasSubstr("LAZ chunk table lists 1000 points in 1 chunks, but the header says 1065 points"));
}

TEST_F(LazCorrupt, ChunkRunsPastTheTable) {
  const Bytes chunk = tinopt::laz::test::only_chunk(s);
  const Bytes table = tinopt::laz::encode_chunk_table({static_cast<std::uint32_t>(chunk.size() + 1)});
  const Bytes f = tinopt::laz::test::rebuild(s, {chunk}, 50000, 1065, table);
  EXPECT_THAT(error_of(f), HasSubstr(": byte " + std::to_string(pointer_at + 8) + ": LAZ chunk 1 of 1 (" +
                                     std::to_string(chunk.size() + 1) + " bytes per the chunk table"));
}

TEST_F(LazCorrupt, DecoderRunsPastItsChunk) {
  Bytes chunk = tinopt::laz::test::only_chunk(s);
  chunk.resize(chunk.size() - 200);  // the table agrees, but the coded stream is cut short
  const Bytes table = tinopt::laz::encode_chunk_table({static_cast<std::uint32_t>(chunk.size())});
  const Bytes f = tinopt::laz::test::rebuild(s, {chunk}, 50000, 1065, table);
  const std::uint64_t coded = pointer_at + 8 + 34;  // after the raw first record
  EXPECT_EQ(error_of(f), s.path + ": byte " + std::to_string(pointer_at + 8 + chunk.size()) +
                             ": LAZ arithmetic decoder ran past the end of its " + std::to_string(chunk.size() - 34) +
                             "-byte chunk/layer starting at byte " + std::to_string(coded) + " (truncated or corrupt data)");
}

TEST_F(LazCorrupt, ChunkShorterThanItsRawFirstRecord) {
  const Bytes chunk(20, 0);
  const Bytes f = tinopt::laz::test::rebuild(s, {chunk}, 50000, 1065, tinopt::laz::encode_chunk_table({20}));
  EXPECT_THAT(error_of(f), HasSubstr("LAZ chunk of 20 bytes cannot hold its first (uncompressed) record of 34 bytes"));
}

TEST_F(LazCorrupt, FlippedItemVersion) {
  Bytes f = s.file;
  set<std::uint16_t>(f, s.vlr_payload + 34 + 4, 1);  // point10 version 2 -> 1
  EXPECT_THAT(error_of(f), HasSubstr(s.path + ": LAZ item point10 (item type 6 version 1) is not supported with compressor 2"));
  f = s.file;
  set<std::uint16_t>(f, s.vlr_payload + 34 + 6, 42);  // an unknown item type
  EXPECT_THAT(error_of(f), HasSubstr("LAZ item (unknown item type 42 version 2) is not supported"));
}

TEST_F(LazCorrupt, UnsupportedCompressorAndCoder) {
  Bytes f = s.file;
  set<std::uint16_t>(f, s.vlr_payload, 1);
  EXPECT_EQ(error_of(f), s.path + ": LAZ compressor 1 (point-wise, unchunked) is not supported");
  f = s.file;
  set<std::uint16_t>(f, s.vlr_payload + 2, 1);
  EXPECT_THAT(error_of(f), HasSubstr("LAZ coder 1 is not supported"));
}

TEST_F(LazCorrupt, ItemSizesMustAddUpToTheRecordLength) {
  EXPECT_THROW(
      {
        try {
          tinopt::laz::parse_laz_vlr(s.path, s.file.data() + s.vlr_payload, s.vlr_bytes, s.vlr_payload, 35);
        } catch (const tinopt::Error& e) {
          EXPECT_THAT(e.what(), HasSubstr("the items cover 34 bytes per point but the header's point record length is 35"));
          throw;
        }
      },
      tinopt::Error);
  EXPECT_THROW(tinopt::laz::parse_laz_vlr(s.path, s.file.data() + s.vlr_payload, 20, s.vlr_payload, 34), tinopt::Error);
}

TEST_F(LazCorrupt, RandomDamageNeverCrashes) {
  // Random bytes flipped in the coded points: the decoder either notices (tinopt::Error) or decodes other
  // records; it must never read outside its buffers (checked under ASan) nor throw anything else.
  const Bytes twin = twin_records(sample("simple.las"));
  std::mt19937 rng(7);
  int noticed = 0;
  const int rounds = 150;
  for (int round = 0; round < rounds; ++round) {
    Bytes f = s.file;
    const std::size_t lo = pointer_at + 8 + 34, hi = s.table_offset - 8;  // clear of the final flush bytes
    for (int k = 0; k < 1 + round % 4; ++k) f[lo + rng() % (hi - lo)] ^= static_cast<std::uint8_t>(1 + rng() % 255);
    const Decoded d = decode(s, f);
    if (!d.error.empty() || d.records != twin) ++noticed;
  }
  EXPECT_GE(noticed, rounds - 5);
  // A file cut anywhere in the point data or the chunk table is an error, never a short read.
  for (std::size_t cut = pointer_at; cut < s.file.size(); cut += 97) {
    const Bytes f(s.file.begin(), s.file.begin() + static_cast<std::ptrdiff_t>(cut));
    EXPECT_NE(error_of(f), "") << "cut at " << cut;
  }
}

// ---- The arithmetic decoder on hand-made bytes ----

TEST(LazArithmetic, RawBitsAreTheLeadingBytes) {
  // A fresh interval is 2^32 - 1 wide: 16 raw bits are the first two bytes; the rest shifts in.
  const Bytes b = {0x12, 0x34, 0x00, 0x00, 0x00, 0x00};
  ArithmeticDecoder dec(b.data(), b.data() + b.size(), 0, "hand");
  EXPECT_EQ(dec.read_short(), 0x1234u);
  EXPECT_EQ(dec.bytes_read(), 6u);  // the 4 initial bytes plus 2 to renormalise 0xFFFF back above 2^24
  const Bytes c = {0xAB, 0x00, 0x00, 0x00, 0x00};
  ArithmeticDecoder d2(c.data(), c.data() + c.size(), 0, "hand");
  EXPECT_EQ(d2.read_byte(), 0xABu);
}

TEST(LazArithmetic, FreshModelsSplitTheIntervalEvenly) {
  // A fresh bit model says P(0) = 1/2: the split is at 2^12 * (0xFFFFFFFF >> 13) = 0x7FFFF000.
  const Bytes low = {0x7F, 0xFF, 0xEF, 0xFF, 0, 0, 0, 0}, high = {0x7F, 0xFF, 0xF0, 0x00, 0, 0, 0, 0};
  BitModel m1, m2;
  ArithmeticDecoder d1(low.data(), low.data() + low.size(), 0, "hand"), d2(high.data(), high.data() + high.size(), 0, "hand");
  EXPECT_EQ(d1.decode_bit(m1), 0u);
  EXPECT_EQ(d2.decode_bit(m2), 1u);
  // Four symbols, uniform: boundaries at k * 8192 * (0xFFFFFFFF >> 15); 0x80000000 lies in the third.
  const Bytes mid = {0x80, 0, 0, 0, 0, 0, 0, 0}, top = {0xFF, 0xFF, 0xFF, 0xFE, 0, 0, 0, 0};
  SymbolModel s1(4), s2(4), s3(40);
  ArithmeticDecoder d3(mid.data(), mid.data() + mid.size(), 0, "hand"), d4(top.data(), top.data() + top.size(), 0, "hand");
  EXPECT_EQ(d3.decode_symbol(s1), 2u);
  EXPECT_EQ(d4.decode_symbol(s2), 3u);
  ArithmeticDecoder d5(top.data(), top.data() + top.size(), 0, "hand");
  EXPECT_EQ(d5.decode_symbol(s3), 39u);  // the lookup-table path (more than 16 symbols) agrees
}

TEST(LazArithmetic, AllZeroStreamDecodesZerosAndThePrediction) {
  const Bytes zeros(64, 0);
  ArithmeticDecoder dec(zeros.data(), zeros.data() + zeros.size(), 0, "hand");
  BitModel bit;
  for (int i = 0; i < 20; ++i) EXPECT_EQ(dec.decode_bit(bit), 0u);
  IntegerDecompressor ic(16);
  ic.init();
  EXPECT_EQ(ic.decompress(dec, 1234), 1234);  // k = 0 and a 0 corrector
  EXPECT_EQ(ic.k(), 0u);
}

TEST(LazArithmetic, RunningPastTheEndIsAPreciseError) {
  const Bytes b = {1, 2, 3};
  try {
    ArithmeticDecoder dec(b.data(), b.data() + b.size(), 1000, "f.laz");
    FAIL() << "no error";
  } catch (const tinopt::Error& e) {
    EXPECT_EQ(std::string(e.what()), "f.laz: byte 1003: LAZ arithmetic decoder ran past the end of its 3-byte chunk/layer "
                                     "starting at byte 1000 (truncated or corrupt data)");
  }
  const Bytes four = {0, 0, 0, 0};
  ArithmeticDecoder dec(four.data(), four.data() + four.size(), 0, "f.laz");
  EXPECT_THROW(dec.read_int(), tinopt::Error);  // 32 raw bits need more than the 4 bytes there are
  ArithmeticDecoder empty;
  empty.init(nullptr, nullptr, 0, "f.laz", false);  // an empty layer: set up without reading
  EXPECT_EQ(empty.bytes_read(), 0u);
}

TEST(LazArithmetic, EncoderRoundTripOfEveryKind) {
  // Values of every magnitude class k (0..32), all contexts, raw bits of every width, and models adapting.
  std::mt19937 rng(3);
  std::vector<std::int32_t> values;
  for (int k = 0; k <= 31; ++k)
    for (int i = 0; i < 20; ++i) values.push_back(static_cast<std::int32_t>(rng() >> (31 - k)) * (i % 2 ? -1 : 1));
  values.push_back(INT32_MIN);
  values.push_back(INT32_MAX);
  ArithmeticEncoder enc;
  IntegerEncoder e32(32, 3), e16(16, 2), e8(8, 1, 4);
  BitModel bit_e;
  SymbolModel sym_e(300);
  for (std::size_t i = 0; i < values.size(); ++i) {
    e32.compress(enc, values[i > 0 ? i - 1 : 0], values[i], i % 3);
    e16.compress(enc, 30000, static_cast<std::int32_t>(static_cast<std::uint32_t>(values[i]) & 0xFFFF), i % 2);
    e8.compress(enc, 7, static_cast<std::int32_t>(static_cast<std::uint32_t>(values[i]) & 0xFF));
    enc.encode_bit(bit_e, values[i] & 1);
    enc.encode_symbol(sym_e, static_cast<std::uint32_t>(values[i]) % 300);
    enc.write_bits(1 + i % 32, static_cast<std::uint32_t>(values[i]) >> (31 - i % 32));
  }
  const Bytes coded = enc.finish();
  ArithmeticDecoder dec(coded.data(), coded.data() + coded.size(), 0, "roundtrip");
  IntegerDecompressor d32(32, 3), d16(16, 2), d8(8, 1, 4);
  d32.init();
  d16.init();
  d8.init();
  BitModel bit_d;
  SymbolModel sym_d(300);
  for (std::size_t i = 0; i < values.size(); ++i) {
    ASSERT_EQ(d32.decompress(dec, values[i > 0 ? i - 1 : 0], i % 3), values[i]) << i;
    ASSERT_EQ(static_cast<std::uint32_t>(d16.decompress(dec, 30000, i % 2)), static_cast<std::uint32_t>(values[i]) & 0xFFFF) << i;
    ASSERT_EQ(static_cast<std::uint32_t>(d8.decompress(dec, 7)), static_cast<std::uint32_t>(values[i]) & 0xFF) << i;
    ASSERT_EQ(dec.decode_bit(bit_d), static_cast<std::uint32_t>(values[i] & 1)) << i;
    ASSERT_EQ(dec.decode_symbol(sym_d), static_cast<std::uint32_t>(values[i]) % 300) << i;
    ASSERT_EQ(dec.read_bits(1 + i % 32), static_cast<std::uint32_t>(values[i]) >> (31 - i % 32)) << i;
  }
  EXPECT_EQ(dec.bytes_read(), coded.size());  // the decoder ends exactly where the encoder flushed
}

// ---- The LAS reader ----

TEST(LazReader, LazFormatByteWithoutTheVlrIsAnError) {
  REQUIRE_SAMPLE(sample("simple.laz"));
  const LazSample s = load_sample("simple.laz");
  Bytes f = s.file;
  std::memcpy(f.data() + s.vlr_payload - 54 + 2, "not laszip", 11);  // the VLR's user id
  tinopt::test::TempDir tmp;
  const std::string path = tmp / "novlr.laz";
  tinopt::test::write_file(path, std::string(f.begin(), f.end()));
  try {
    tinopt::read_las_points(path);
    FAIL() << "no error";
  } catch (const tinopt::Error& e) {
    EXPECT_THAT(e.what(), HasSubstr(path + ": the point format byte (byte 104) says LAZ (compressed) but there is no "
                                           "'laszip encoded'/22204 VLR"));
  }
}

}  // namespace
