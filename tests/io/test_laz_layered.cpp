// Tests of the layered LAZ chunk decoder (compressor 3, point formats 6-8): the shared sample files decoded
// chunk by chunk against their uncompressed twins, and corrupt copies of them in memory.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <optional>
#include <string>
#include <vector>

#include "core/error.h"
#include "io/laz/laz_decoder.h"
#include "io/laz/laz_items_v3.h"
#include "io/laz/laz_vlr.h"
#include "test_util.h"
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

// The running median of five, as the format defines it (for the test encoder).
class Median5Ref {
 public:
  std::int32_t get() const { return v_[2]; }
  void add(std::int32_t x) {
    if (high_) {
      if (x < v_[2]) {
        v_[4] = v_[3];
        v_[3] = v_[2];
        if (x < v_[0]) { v_[2] = v_[1]; v_[1] = v_[0]; v_[0] = x; }
        else if (x < v_[1]) { v_[2] = v_[1]; v_[1] = x; }
        else v_[2] = x;
      } else {
        if (x < v_[3]) { v_[4] = v_[3]; v_[3] = x; } else v_[4] = x;
        high_ = false;
      }
    } else {
      if (v_[2] < x) {
        v_[0] = v_[1];
        v_[1] = v_[2];
        if (v_[4] < x) { v_[2] = v_[3]; v_[3] = v_[4]; v_[4] = x; }
        else if (v_[3] < x) { v_[2] = v_[3]; v_[3] = x; }
        else v_[2] = x;
      } else {
        if (v_[1] < x) { v_[0] = v_[1]; v_[1] = x; } else v_[0] = x;
        high_ = true;
      }
    }
  }
 private:
  std::array<std::int32_t, 5> v_{};
  bool high_ = true;
};

// ---- Scanner channel switches, which none of the samples has: a small test encoder makes a chunk ----
// The encoder follows the format description (the mirror image of the decoder's contexts); its models adapt
// exactly like the decoder's so that the streams stay in step.

struct EncModel {
  std::uint32_t n, total = 0, cycle, countdown = 0;
  std::vector<std::uint32_t> cum, counts;
  explicit EncModel(std::uint32_t symbols) : n(symbols), cycle(symbols), cum(symbols), counts(symbols, 1) {
    adapt();
    cycle = countdown = (n + 6) >> 1;
  }
  void adapt() {
    total += cycle;
    if (total > (1u << 15)) {
      total = 0;
      for (std::uint32_t& c : counts) total += (c = (c + 1) >> 1);
    }
    const std::uint32_t scale = 0x80000000u / total;
    std::uint32_t sum = 0;
    for (std::uint32_t k = 0; k < n; ++k) {
      cum[k] = (scale * sum) >> 16;
      sum += counts[k];
    }
    cycle = std::min((5 * cycle) >> 2, (n + 6) << 3);
    countdown = cycle;
  }
};

struct EncBit {
  std::uint32_t p0 = 1u << 12, zeros = 1, total = 2, cycle = 4, countdown = 4;
  void adapt() {
    total += cycle;
    if (total > (1u << 13)) {
      total = (total + 1) >> 1;
      zeros = (zeros + 1) >> 1;
      if (zeros == total) ++total;
    }
    p0 = (zeros * (0x80000000u / total)) >> 18;
    cycle = std::min((5 * cycle) >> 2, 64u);
    countdown = cycle;
  }
};

class Encoder {
 public:
  void symbol(EncModel& m, std::uint32_t sym) {
    const std::uint32_t start = base_;
    const std::uint32_t unit = length_ >> 15;
    const std::uint32_t low = m.cum[sym] * unit;
    base_ += low;
    length_ = sym + 1 == m.n ? length_ - low : m.cum[sym + 1] * unit - low;
    if (start > base_) carry();
    if (length_ < (1u << 24)) renorm();
    ++m.counts[sym];
    if (--m.countdown == 0) m.adapt();
  }
  void bit(EncBit& m, std::uint32_t b) {
    const std::uint32_t x = m.p0 * (length_ >> 13);
    if (b == 0) {
      length_ = x;
      ++m.zeros;
    } else {
      const std::uint32_t start = base_;
      base_ += x;
      length_ -= x;
      if (start > base_) carry();
    }
    if (length_ < (1u << 24)) renorm();
    if (--m.countdown == 0) m.adapt();
  }
  void raw(std::uint32_t bits, std::uint32_t v) {  // up to 16 bits
    const std::uint32_t start = base_;
    base_ += v * (length_ >>= bits);
    if (start > base_) carry();
    if (length_ < (1u << 24)) renorm();
  }
  Bytes finish() {
    const std::uint32_t start = base_;
    if (length_ > 2 * (1u << 24)) {
      base_ += 1u << 24;
      length_ = 1u << 23;
    } else {
      base_ += 1u << 23;
      length_ = 1u << 15;
    }
    if (start > base_) carry();
    renorm();
    for (int i = 0; i < 4; ++i) out_.push_back(0);  // the decoder reads 4 bytes ahead
    return out_;
  }

 private:
  void carry() {
    std::size_t i = out_.size();
    while (out_[--i] == 0xFF) out_[i] = 0;
    ++out_[i];
  }
  void renorm() {
    do {
      out_.push_back(static_cast<std::uint8_t>(base_ >> 24));
      base_ <<= 8;
    } while ((length_ <<= 8) < (1u << 24));
  }
  std::uint32_t base_ = 0, length_ = 0xFFFFFFFFu;
  Bytes out_;
};

// 32-bit integer corrections: k = bit count of the correction, then the correction within its k class.
struct EncInteger {
  std::vector<EncModel> k_models;
  EncBit zero_one;
  std::vector<EncModel> correctors;
  std::uint32_t k = 0;
  explicit EncInteger(std::uint32_t contexts) : k_models(contexts, EncModel(33)) {
    for (std::uint32_t i = 1; i <= 32; ++i) correctors.emplace_back(1u << std::min(i, 8u));
  }
  void compress(Encoder& e, std::int32_t predicted, std::int32_t real, std::uint32_t context) {
    const std::int32_t c = real - predicted;
    std::uint32_t c1 = c <= 0 ? static_cast<std::uint32_t>(-static_cast<std::int64_t>(c)) : static_cast<std::uint32_t>(c - 1);
    for (k = 0; c1; ++k) c1 >>= 1;
    e.symbol(k_models[context], k);
    if (k == 0) {
      e.bit(zero_one, static_cast<std::uint32_t>(c));
      return;
    }
    const std::uint32_t v = c < 0 ? static_cast<std::uint32_t>(c + ((1 << k) - 1)) : static_cast<std::uint32_t>(c - 1);
    if (k <= 8) {
      e.symbol(correctors[k - 1], v);
    } else {
      e.symbol(correctors[k - 1], v >> (k - 8));
      e.raw(k - 8, v & ((1u << (k - 8)) - 1));
    }
  }
};

struct TestPoint14 {
  std::int32_t x, y, z;
  unsigned channel, n, r;
  std::uint16_t grey;
  std::uint8_t extra;
};

// Record of format 7 plus one extra byte (37 bytes); the fields not listed stay as in `base`.
Bytes record_of(const TestPoint14& p, const Bytes& base) {
  Bytes rec = base;
  put32(rec, 0, static_cast<std::uint32_t>(p.x));
  put32(rec, 4, static_cast<std::uint32_t>(p.y));
  put32(rec, 8, static_cast<std::uint32_t>(p.z));
  rec[14] = static_cast<std::uint8_t>(p.r | (p.n << 4));
  rec[15] = static_cast<std::uint8_t>((rec[15] & 0xCF) | (p.channel << 4));
  for (int i = 0; i < 3; ++i) {
    rec[30 + 2 * i] = static_cast<std::uint8_t>(p.grey);
    rec[31 + 2 * i] = static_cast<std::uint8_t>(p.grey >> 8);
  }
  rec[36] = p.extra;
  return rec;
}

constexpr std::uint8_t kGroup[4][4] = {{0, 1, 2, 3}, {1, 0, 1, 3}, {2, 1, 2, 4}, {3, 3, 4, 5}};  // n, r <= 3

// Encodes the points into a layered chunk: the XY, Z, RGB and extra-byte layers; the others empty.
Bytes encode_chunk(const std::vector<TestPoint14>& pts, const Bytes& base) {
  struct PointCtx {
    bool used = false;
    TestPoint14 last{};
    std::vector<EncModel> changed = std::vector<EncModel>(8, EncModel(128));
    EncModel step{3}, return_step{13};
    std::vector<std::optional<EncModel>> n_models = std::vector<std::optional<EncModel>>(16);
    EncInteger dx{2}, dy{22}, z{20};
    std::vector<Median5Ref> mx = std::vector<Median5Ref>(12), my = std::vector<Median5Ref>(12);
    std::array<std::int32_t, 8> last_z{};
  };
  struct ColorCtx {
    bool used = false;
    std::uint16_t last = 0;
    std::uint8_t last_extra = 0;
    EncModel used_bits{128}, lo{256}, hi{256}, extra{256};
  };
  std::array<PointCtx, 4> pc;
  std::array<ColorCtx, 4> cc;
  Encoder xy, zl, rgb, ex;
  unsigned cur = pts[0].channel, ccur = cur;
  pc[cur].used = cc[cur].used = true;
  pc[cur].last = pts[0];
  pc[cur].last_z.fill(pts[0].z);
  cc[cur].last = pts[0].grey;
  cc[cur].last_extra = pts[0].extra;
  for (std::size_t i = 1; i < pts.size(); ++i) {
    const TestPoint14& p = pts[i];
    PointCtx& old = pc[cur];
    const unsigned prev_kind = (old.last.r == 1 ? 1u : 0u) + (old.last.r >= old.last.n ? 2u : 0u);
    if (p.channel != cur && !pc[p.channel].used) {
      pc[p.channel].used = true;
      pc[p.channel].last = old.last;
      pc[p.channel].last_z.fill(old.last.z);
    }
    PointCtx& c = pc[p.channel];
    const unsigned rcode = p.r == c.last.r ? 0 : p.r == (c.last.r + 1) % 16 ? 1 : p.r == (c.last.r + 15) % 16 ? 2 : 3;
    const unsigned changes = (p.channel != cur ? 64u : 0u) | (p.n != c.last.n ? 4u : 0u) | rcode;
    xy.symbol(old.changed[prev_kind], changes);
    if (p.channel != cur) xy.symbol(old.step, (p.channel + 4 - cur - 1) % 4);
    if (changes & 4) {
      if (!c.n_models[c.last.n]) c.n_models[c.last.n].emplace(16);
      xy.symbol(*c.n_models[c.last.n], p.n);
    }
    if (rcode == 3) xy.symbol(c.return_step, (p.r + 16 - c.last.r - 2) % 16);
    const unsigned group = kGroup[p.n][p.r] << 1;
    const std::int32_t dx = p.x - c.last.x, dy = p.y - c.last.y;
    c.dx.compress(xy, c.mx[group].get(), dx, p.n == 1);
    c.mx[group].add(dx);
    c.dy.compress(xy, c.my[group].get(), dy, (p.n == 1) + (c.dx.k < 20 ? c.dx.k & ~1u : 20));
    c.my[group].add(dy);
    const std::uint32_t kxy = (c.dx.k + c.dy.k) / 2;
    const unsigned depth = std::min(p.n > p.r ? p.n - p.r : p.r - p.n, 7u);
    c.z.compress(zl, c.last_z[depth], p.z, (p.n == 1) + (kxy < 18 ? kxy & ~1u : 18));
    c.last_z[depth] = p.z;
    c.last = p;
    cur = p.channel;

    // Colour and extra byte: on a switch to a channel already seen, predict from the previous channel's value.
    ColorCtx* last = &cc[ccur];
    if (p.channel != ccur) {
      ccur = p.channel;
      if (!cc[ccur].used) {
        cc[ccur].used = true;
        cc[ccur].last = last->last;
        cc[ccur].last_extra = last->last_extra;
        last = &cc[ccur];
      }
    }
    ColorCtx& m = cc[ccur];
    const bool lo = (p.grey & 0xFF) != (last->last & 0xFF), hi = (p.grey >> 8) != (last->last >> 8);
    rgb.symbol(m.used_bits, (lo ? 1u : 0u) | (hi ? 2u : 0u));  // grey: bit 6 clear, green = blue = red
    if (lo) rgb.symbol(m.lo, static_cast<std::uint8_t>((p.grey & 0xFF) - (last->last & 0xFF)));
    if (hi) rgb.symbol(m.hi, static_cast<std::uint8_t>((p.grey >> 8) - (last->last >> 8)));
    last->last = p.grey;
    ex.symbol(m.extra, static_cast<std::uint8_t>(p.extra - last->last_extra));
    last->last_extra = p.extra;
  }
  const Bytes layers[11] = {xy.finish(), zl.finish(), {}, {}, {}, {}, {}, {}, {}, rgb.finish(), ex.finish()};
  Bytes chunk = record_of(pts[0], base);
  chunk.resize(chunk.size() + 4 + 4 * 11);
  put32(chunk, 37, static_cast<std::uint32_t>(pts.size()));
  for (int i = 0; i < 11; ++i) put32(chunk, 41 + 4 * i, static_cast<std::uint32_t>(layers[i].size()));
  for (const Bytes& l : layers) chunk.insert(chunk.end(), l.begin(), l.end());
  return chunk;
}

TEST(LazLayered, ScannerChannelSwitches) {
  tinopt::Rng rng(11);
  std::vector<TestPoint14> pts;
  TestPoint14 p{1000, -2000, 300, 2, 1, 1, 0x1234, 7};
  for (int i = 0; i < 3000; ++i) {
    if (rng.uniform() < 0.3) p.channel = static_cast<unsigned>(rng.uniform(0, 4));
    p.n = 1 + static_cast<unsigned>(rng.uniform(0, 3));
    p.r = 1 + static_cast<unsigned>(rng.uniform(0, p.n));
    p.x += static_cast<std::int32_t>(rng.uniform(-50, 400));
    p.y += static_cast<std::int32_t>(rng.uniform(-3000, 3000));
    p.z += static_cast<std::int32_t>(rng.uniform(-100, 100));
    if (rng.uniform() < 0.5) p.grey = static_cast<std::uint16_t>(rng.uniform(0, 65536));
    p.extra = static_cast<std::uint8_t>(p.extra + rng.uniform(0, 3));
    pts.push_back(p);
  }
  Bytes base(37, 0);
  base[12] = 77;                 // intensity, constant: its layer stays empty
  base[16] = 2;                  // classification
  put32(base, 22, 0x40000000u);  // some GPS time bits, constant
  const Bytes chunk = encode_chunk(pts, base);
  LazVlr vlr;
  vlr.compressor = tinopt::laz::kCompressorLayeredChunked;
  vlr.items = {{tinopt::laz::kItemPoint14, 30, 3}, {tinopt::laz::kItemRgb14, 6, 3}, {tinopt::laz::kItemByte14, 1, 3}};
  Bytes out(pts.size() * 37);
  decode_layered_chunk("switch.laz", vlr, chunk.data(), chunk.size(), 100, static_cast<std::uint32_t>(pts.size()), 37, out.data());
  std::size_t bad = 0, switches = 0;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    if (i > 0 && pts[i].channel != pts[i - 1].channel) ++switches;
    const Bytes want = record_of(pts[i], base);
    if (std::memcmp(out.data() + i * 37, want.data(), 37) != 0 && bad++ < 5) ADD_FAILURE() << "record " << i << " differs";
  }
  EXPECT_EQ(bad, 0u);
  EXPECT_GT(switches, 500u);
}

// ---- Corrupt input: precise errors, never a read outside the chunk (ASan checks the latter) ----

using tinopt::test::error_of;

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

TEST_F(LazLayeredCorrupt, EmptyFirstLayer) {
  put32(chunk, size_field(0), 0);
  EXPECT_THAT(decode_copy(c.points), HasSubstr("LAZ chunk at byte " + std::to_string(c.offset) +
                                               ": the channel/returns/XY layer is empty (size at byte " +
                                               std::to_string(c.offset + size_field(0)) + ") but the chunk has 1000 points"));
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
