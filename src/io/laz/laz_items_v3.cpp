// Layered chunks (LAZ compressor 3) for LAS 1.4 point formats 6, 7 and 8: items point14, rgb14, rgbnir14 and
// byte14, all version 3.
//
// A layered chunk stores its first point raw, then the number of points, then the byte size of every layer,
// then the layers. Each layer is an independent arithmetic-coded stream carrying one group of fields for all
// the following points, so a reader can skip fields it does not need; a layer of zero bytes means the field
// keeps the first point's value in the whole chunk. Every item keeps four sets of models and predictions, one
// per scanner channel (0-3); the point14 item decodes the channel and the other items follow it.
#include "io/laz/laz_items_v3.h"

#include <array>
#include <cstring>
#include <memory>
#include <optional>
#include <vector>

#include "core/error.h"
#include "io/laz/laz_arithmetic.h"
#include "io/laz/laz_integer.h"
#include "io/laz/laz_median.h"

namespace tinopt::laz {
namespace {

constexpr std::uint32_t kPoint14Size = 30;
constexpr std::uint32_t kChannels = 4;

// The nine point14 layers, in the order of their sizes in the chunk.
enum Point14Layer : unsigned {
  kLayerReturnsXY,
  kLayerZ,
  kLayerClassification,
  kLayerFlags,
  kLayerIntensity,
  kLayerScanAngle,
  kLayerUserData,
  kLayerPointSource,
  kLayerGpsTime,
  kPoint14Layers
};
constexpr const char* kPoint14LayerNames[kPoint14Layers] = {
    "channel/returns/XY", "Z", "classification", "flags", "intensity", "scan angle", "user data", "point source", "GPS time"};

std::string num(std::uint64_t v) { return std::to_string(v); }

std::uint16_t load16(const std::uint8_t* p) { return static_cast<std::uint16_t>(p[0] | (p[1] << 8)); }
std::uint32_t load32(const std::uint8_t* p) {
  return static_cast<std::uint32_t>(p[0]) | (static_cast<std::uint32_t>(p[1]) << 8) |
         (static_cast<std::uint32_t>(p[2]) << 16) | (static_cast<std::uint32_t>(p[3]) << 24);
}
std::uint64_t load64(const std::uint8_t* p) { return load32(p) | (static_cast<std::uint64_t>(load32(p + 4)) << 32); }
void store16(std::uint8_t* p, std::uint16_t v) {
  p[0] = static_cast<std::uint8_t>(v);
  p[1] = static_cast<std::uint8_t>(v >> 8);
}
void store32(std::uint8_t* p, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) p[i] = static_cast<std::uint8_t>(v >> (8 * i));
}
void store64(std::uint8_t* p, std::uint64_t v) {
  store32(p, static_cast<std::uint32_t>(v));
  store32(p + 4, static_cast<std::uint32_t>(v >> 32));
}

// Coordinate and time deltas are defined modulo 2^32 (2^64 for time); unsigned arithmetic avoids signed overflow.
std::int32_t add_wrap(std::int32_t a, std::int32_t b) {
  return static_cast<std::int32_t>(static_cast<std::uint32_t>(a) + static_cast<std::uint32_t>(b));
}
std::int32_t mul_wrap(std::int32_t a, std::int32_t b) {
  return static_cast<std::int32_t>(static_cast<std::uint32_t>(a) * static_cast<std::uint32_t>(b));
}
std::uint64_t add_wrap64(std::uint64_t a, std::int32_t b) {
  return a + static_cast<std::uint64_t>(static_cast<std::int64_t>(b));
}

// One of the 6 XY-predictor groups for (number of returns n, return number r): single, first, last and
// intermediate returns of short pulses get their own group; the table also covers r > n and zero values.
constexpr std::uint8_t kReturnGroup[16][16] = {
    {0, 1, 2, 3, 4, 5, 3, 4, 4, 5, 5, 5, 5, 5, 5, 5}, {1, 0, 1, 3, 3, 3, 3, 3, 3, 3, 3, 3, 3, 3, 3, 3},
    {2, 1, 2, 4, 4, 4, 4, 4, 4, 4, 4, 3, 3, 3, 3, 3}, {3, 3, 4, 5, 4, 4, 4, 4, 4, 4, 4, 4, 4, 4, 4, 4},
    {4, 3, 4, 4, 5, 4, 4, 4, 4, 4, 4, 4, 4, 4, 4, 4}, {5, 3, 4, 4, 4, 5, 4, 4, 4, 4, 4, 4, 4, 4, 4, 4},
    {3, 3, 4, 4, 4, 4, 5, 4, 4, 4, 4, 4, 4, 4, 4, 4}, {4, 3, 4, 4, 4, 4, 4, 5, 4, 4, 4, 4, 4, 4, 4, 4},
    {4, 3, 4, 4, 4, 4, 4, 4, 5, 4, 4, 4, 4, 4, 4, 4}, {5, 3, 4, 4, 4, 4, 4, 4, 4, 5, 4, 4, 4, 4, 4, 4},
    {5, 3, 4, 4, 4, 4, 4, 4, 4, 4, 5, 4, 4, 4, 4, 4}, {5, 3, 3, 4, 4, 4, 4, 4, 4, 4, 4, 5, 5, 4, 4, 4},
    {5, 3, 3, 4, 4, 4, 4, 4, 4, 4, 4, 5, 5, 5, 4, 4}, {5, 3, 3, 4, 4, 4, 4, 4, 4, 4, 4, 4, 5, 5, 5, 4},
    {5, 3, 3, 4, 4, 4, 4, 4, 4, 4, 4, 4, 4, 5, 5, 5}, {5, 3, 3, 4, 4, 4, 4, 4, 4, 4, 4, 4, 4, 4, 5, 5}};

// How deep a return lies in its pulse, |n - r| capped at 7: selects the Z prediction.
unsigned return_depth(unsigned n, unsigned r) {
  const unsigned d = n > r ? n - r : r - n;
  return d < 7 ? d : 7;
}

// The point14 fields as the predictor sees them; GPS time is kept as its raw 64 bits because the time
// deltas are integer differences of those bits.
struct Point14 {
  std::int32_t x = 0, y = 0, z = 0;
  std::uint16_t intensity = 0;
  std::uint8_t return_number = 0, number_of_returns = 0;
  std::uint8_t class_flags = 0, channel = 0, scan_direction = 0, edge = 0;
  std::uint8_t classification = 0, user_data = 0;
  std::int16_t scan_angle = 0;
  std::uint16_t point_source = 0;
  std::uint64_t gps_bits = 0;
  bool gps_changed = false;  // whether this point's GPS time differed from its predecessor's
};

Point14 parse_point14(const std::uint8_t* p) {
  Point14 q;
  q.x = static_cast<std::int32_t>(load32(p));
  q.y = static_cast<std::int32_t>(load32(p + 4));
  q.z = static_cast<std::int32_t>(load32(p + 8));
  q.intensity = load16(p + 12);
  q.return_number = p[14] & 0x0F;
  q.number_of_returns = p[14] >> 4;
  q.class_flags = p[15] & 0x0F;
  q.channel = (p[15] >> 4) & 0x03;
  q.scan_direction = (p[15] >> 6) & 1;
  q.edge = p[15] >> 7;
  q.classification = p[16];
  q.user_data = p[17];
  q.scan_angle = static_cast<std::int16_t>(load16(p + 18));
  q.point_source = load16(p + 20);
  q.gps_bits = load64(p + 22);
  return q;
}

void write_point14(const Point14& q, std::uint8_t* p) {
  store32(p, static_cast<std::uint32_t>(q.x));
  store32(p + 4, static_cast<std::uint32_t>(q.y));
  store32(p + 8, static_cast<std::uint32_t>(q.z));
  store16(p + 12, q.intensity);
  p[14] = static_cast<std::uint8_t>(q.return_number | (q.number_of_returns << 4));
  p[15] = static_cast<std::uint8_t>(q.class_flags | (q.channel << 4) | (q.scan_direction << 6) | (q.edge << 7));
  p[16] = q.classification;
  p[17] = q.user_data;
  store16(p + 18, static_cast<std::uint16_t>(q.scan_angle));
  store16(p + 20, q.point_source);
  store64(p + 22, q.gps_bits);
}

// A layer's bytes inside the chunk and where they are in the file.
struct Layer {
  const std::uint8_t* data = nullptr;
  std::uint32_t size = 0;
  std::uint64_t file_offset = 0;
};

// Starts a layer's decoder if the layer has bytes; returns whether it did (an empty layer = unchanged field).
bool open_layer(ArithmeticDecoder& dec, const Layer& layer, const std::string& path) {
  if (layer.size == 0) return false;
  dec.init(layer.data, layer.data + layer.size, layer.file_offset, path);
  return true;
}

// Returns the lazily created model in `slot`: most of the 16 or 64 possible contexts never occur.
SymbolModel& lazy_model(std::optional<SymbolModel>& slot, std::uint32_t symbols) {
  if (!slot) slot.emplace(symbols);
  return *slot;
}

// ---- point14 ----

// GPS time coding: a prediction is the last delta times a small multiplier; up to four time sequences
// (interleaved flight lines or scanners) are tracked, and codes beyond the multipliers switch between them.
constexpr std::int32_t kGpsMultiMax = 500;
constexpr std::int32_t kGpsMultiMin = -10;
constexpr std::uint32_t kGpsCodeNewSequence = kGpsMultiMax - kGpsMultiMin + 1;  // 511
constexpr std::uint32_t kGpsMultiSymbols = kGpsMultiMax - kGpsMultiMin + 5;      // 515: + 3 sequence switches
constexpr std::uint32_t kGpsZeroDiffSymbols = 5;  // 32-bit delta, new sequence, 3 sequence switches

class Point14Decoder {
 public:
  Point14Decoder(const std::string& path, const Layer* layers) {
    for (unsigned i = 0; i < kPoint14Layers; ++i) changed_[i] = open_layer(dec_[i], layers[i], path);
  }

  void start(const std::uint8_t* raw) {
    const Point14 first = parse_point14(raw);
    current_ = first.channel;
    init_context(current_, first);
  }

  unsigned channel() const { return current_; }

  void decode(std::uint8_t* out) {
    Context* c = ctx_[current_].get();
    Point14* last = &c->last;
    ArithmeticDecoder& d = dec_[kLayerReturnsXY];

    // Which fields changed, in the context of the previous point's return kind and time change.
    unsigned prev_kind = (last->return_number == 1 ? 1u : 0u) + (last->return_number >= last->number_of_returns ? 2u : 0u) +
                         (last->gps_changed ? 4u : 0u);
    const std::uint32_t changes = d.decode_symbol(c->changed_values[prev_kind]);

    if (changes & (1u << 6)) {  // another scanner channel: continue from that channel's own last point
      const unsigned next = (current_ + d.decode_symbol(c->channel_step) + 1) % kChannels;
      if (!ctx_[next]) init_context(next, *last);
      current_ = next;
      c = ctx_[current_].get();
      last = &c->last;
      last->channel = static_cast<std::uint8_t>(next);
    }
    const bool point_source_changed = changes & (1u << 5);
    const bool gps_changed = changes & (1u << 4);
    const bool scan_angle_changed = changes & (1u << 3);

    const unsigned last_n = last->number_of_returns;
    const unsigned last_r = last->return_number;
    unsigned n = last_n;
    if (changes & (1u << 2)) {
      n = d.decode_symbol(lazy_model(c->number_of_returns[last_n], 16));
      last->number_of_returns = static_cast<std::uint8_t>(n);
    }
    unsigned r = last_r;
    switch (changes & 3u) {
      case 0: break;
      case 1: r = (last_r + 1) % 16; break;
      case 2: r = (last_r + 15) % 16; break;
      default:
        // A bigger jump: coded absolutely when the time changed (a new pulse), else as a step of 2..14.
        if (gps_changed)
          r = d.decode_symbol(lazy_model(c->return_number[last_r], 16));
        else
          r = (last_r + d.decode_symbol(c->return_step) + 2) % 16;
        break;
    }
    last->return_number = static_cast<std::uint8_t>(r);

    const unsigned group = (kReturnGroup[n][r] << 1) | (gps_changed ? 1u : 0u);
    const unsigned depth = return_depth(n, r);
    const unsigned kind = (r == 1 ? 2u : 0u) + (r >= n ? 1u : 0u);  // 3 single, 2 first, 1 last, 0 intermediate

    const std::int32_t dx = c->dx.decompress(d, c->dx_median[group].get(), n == 1 ? 1 : 0);
    last->x = add_wrap(last->x, dx);
    c->dx_median[group].add(dx);
    const std::uint32_t kx = c->dx.k();
    const std::int32_t dy = c->dy.decompress(d, c->dy_median[group].get(), (n == 1 ? 1 : 0) + (kx < 20 ? kx & ~1u : 20));
    last->y = add_wrap(last->y, dy);
    c->dy_median[group].add(dy);

    if (changed_[kLayerZ]) {
      const std::uint32_t kxy = (c->dx.k() + c->dy.k()) / 2;
      last->z = c->z->decompress(dec_[kLayerZ], c->last_z[depth], (n == 1 ? 1 : 0) + (kxy < 18 ? kxy & ~1u : 18));
      c->last_z[depth] = last->z;
    }
    if (changed_[kLayerClassification]) {
      const unsigned cc = ((last->classification & 0x1Fu) << 1) + (kind == 3 ? 1u : 0u);
      last->classification = static_cast<std::uint8_t>(dec_[kLayerClassification].decode_symbol(lazy_model(c->classification[cc], 256)));
    }
    if (changed_[kLayerFlags]) {
      const unsigned fc = (last->edge << 5) | (last->scan_direction << 4) | last->class_flags;
      const std::uint32_t flags = dec_[kLayerFlags].decode_symbol(lazy_model(c->flags[fc], 64));
      last->edge = (flags >> 5) & 1;
      last->scan_direction = (flags >> 4) & 1;
      last->class_flags = flags & 0x0F;
    }
    if (changed_[kLayerIntensity]) {
      const unsigned ic = (kind << 1) | (gps_changed ? 1u : 0u);
      last->intensity = static_cast<std::uint16_t>(c->intensity->decompress(dec_[kLayerIntensity], c->last_intensity[ic], kind));
      c->last_intensity[ic] = last->intensity;
    }
    if (changed_[kLayerScanAngle] && scan_angle_changed)
      last->scan_angle = static_cast<std::int16_t>(c->scan_angle->decompress(dec_[kLayerScanAngle], last->scan_angle, gps_changed ? 1 : 0));
    if (changed_[kLayerUserData])
      last->user_data = static_cast<std::uint8_t>(dec_[kLayerUserData].decode_symbol(lazy_model(c->user_data[last->user_data / 4], 256)));
    if (changed_[kLayerPointSource] && point_source_changed)
      last->point_source = static_cast<std::uint16_t>(c->point_source->decompress(dec_[kLayerPointSource], last->point_source));
    if (changed_[kLayerGpsTime] && gps_changed) {
      decode_gps(*c);
      last->gps_bits = c->seq_time[c->seq_last];
    }
    write_point14(*last, out);
    last->gps_changed = gps_changed;
  }

 private:
  struct Context {
    Point14 last;
    std::array<SymbolModel, 8> changed_values{SymbolModel(128), SymbolModel(128), SymbolModel(128), SymbolModel(128),
                                              SymbolModel(128), SymbolModel(128), SymbolModel(128), SymbolModel(128)};
    SymbolModel channel_step{3};
    SymbolModel return_step{13};
    std::array<std::optional<SymbolModel>, 16> number_of_returns;
    std::array<std::optional<SymbolModel>, 16> return_number;
    IntegerDecompressor dx{32, 2};
    IntegerDecompressor dy{32, 22};
    std::array<Median5, 12> dx_median, dy_median;
    // Models of the other layers exist only when their layer has bytes.
    std::optional<IntegerDecompressor> z;
    std::array<std::int32_t, 8> last_z{};
    std::array<std::optional<SymbolModel>, 64> classification;
    std::array<std::optional<SymbolModel>, 64> flags;
    std::optional<IntegerDecompressor> intensity;
    std::array<std::uint16_t, 8> last_intensity{};
    std::optional<IntegerDecompressor> scan_angle;
    std::array<std::optional<SymbolModel>, 64> user_data;
    std::optional<IntegerDecompressor> point_source;
    std::optional<SymbolModel> gps_multi, gps_zero_diff;
    std::optional<IntegerDecompressor> gps;
    unsigned seq_last = 0, seq_next = 0;
    std::array<std::uint64_t, 4> seq_time{};
    std::array<std::int32_t, 4> seq_diff{};
    std::array<std::int32_t, 4> seq_extreme{};
  };

  // A channel's context starts from the point decoded just before it appears.
  void init_context(unsigned channel, const Point14& from) {
    auto c = std::make_unique<Context>();
    c->last = from;
    c->last.gps_changed = false;
    c->dx.init();
    c->dy.init();
    for (Median5& m : c->dx_median) m.reset();
    for (Median5& m : c->dy_median) m.reset();
    if (changed_[kLayerZ]) {
      c->z.emplace(32, 20);
      c->z->init();
    }
    c->last_z.fill(from.z);
    if (changed_[kLayerIntensity]) {
      c->intensity.emplace(16, 4);
      c->intensity->init();
    }
    c->last_intensity.fill(from.intensity);
    if (changed_[kLayerScanAngle]) {
      c->scan_angle.emplace(16, 2);
      c->scan_angle->init();
    }
    if (changed_[kLayerPointSource]) {
      c->point_source.emplace(16);
      c->point_source->init();
    }
    if (changed_[kLayerGpsTime]) {
      c->gps_multi.emplace(kGpsMultiSymbols);
      c->gps_zero_diff.emplace(kGpsZeroDiffSymbols);
      c->gps.emplace(32, 9);
      c->gps->init();
    }
    c->seq_time[0] = from.gps_bits;
    ctx_[channel] = std::move(c);
  }

  // Starts a new time sequence whose upper 32 bits are predicted from the current one and lower 32 bits are raw.
  void new_gps_sequence(Context& c, ArithmeticDecoder& d) {
    c.seq_next = (c.seq_next + 1) & 3;
    const std::int32_t high = c.gps->decompress(d, static_cast<std::int32_t>(c.seq_time[c.seq_last] >> 32), 8);
    c.seq_time[c.seq_next] = (static_cast<std::uint64_t>(static_cast<std::uint32_t>(high)) << 32) | d.read_int();
    c.seq_last = c.seq_next;
    c.seq_diff[c.seq_last] = 0;
    c.seq_extreme[c.seq_last] = 0;
  }

  // Extreme multipliers replace the reference delta only after they persist, so one outlier does not reset it.
  static void count_extreme(Context& c, std::int32_t diff) {
    if (++c.seq_extreme[c.seq_last] > 3) {
      c.seq_diff[c.seq_last] = diff;
      c.seq_extreme[c.seq_last] = 0;
    }
  }

  void decode_gps(Context& c) {
    ArithmeticDecoder& d = dec_[kLayerGpsTime];
    IntegerDecompressor& ic = *c.gps;
    // A loop, not recursion: each sequence switch is followed by another code, and corrupt data could chain many.
    for (;;) {
      const unsigned s = c.seq_last;
      if (c.seq_diff[s] == 0) {
        const std::uint32_t code = d.decode_symbol(*c.gps_zero_diff);
        if (code == 0) {
          c.seq_diff[s] = ic.decompress(d, 0, 0);
          c.seq_time[s] = add_wrap64(c.seq_time[s], c.seq_diff[s]);
          c.seq_extreme[s] = 0;
          return;
        }
        if (code == 1) {
          new_gps_sequence(c, d);
          return;
        }
        c.seq_last = (s + code - 1) & 3;
        continue;
      }
      const std::uint32_t code = d.decode_symbol(*c.gps_multi);
      if (code == 1) {
        c.seq_time[s] = add_wrap64(c.seq_time[s], ic.decompress(d, c.seq_diff[s], 1));
        c.seq_extreme[s] = 0;
        return;
      }
      if (code < kGpsCodeNewSequence) {
        std::int32_t diff;
        if (code == 0) {
          diff = ic.decompress(d, 0, 7);
          count_extreme(c, diff);
        } else if (code < static_cast<std::uint32_t>(kGpsMultiMax)) {
          const std::int32_t multi = static_cast<std::int32_t>(code);
          diff = ic.decompress(d, mul_wrap(multi, c.seq_diff[s]), code < 10 ? 2 : 3);
        } else if (code == static_cast<std::uint32_t>(kGpsMultiMax)) {
          diff = ic.decompress(d, mul_wrap(kGpsMultiMax, c.seq_diff[s]), 4);
          count_extreme(c, diff);
        } else {
          const std::int32_t multi = kGpsMultiMax - static_cast<std::int32_t>(code);  // -1 .. -10
          if (multi > kGpsMultiMin) {
            diff = ic.decompress(d, mul_wrap(multi, c.seq_diff[s]), 5);
          } else {
            diff = ic.decompress(d, mul_wrap(kGpsMultiMin, c.seq_diff[s]), 6);
            count_extreme(c, diff);
          }
        }
        c.seq_time[s] = add_wrap64(c.seq_time[s], diff);
        return;
      }
      if (code == kGpsCodeNewSequence) {
        new_gps_sequence(c, d);
        return;
      }
      c.seq_last = (s + code - kGpsCodeNewSequence) & 3;
    }
  }

  std::array<ArithmeticDecoder, kPoint14Layers> dec_;
  bool changed_[kPoint14Layers] = {};
  std::array<std::unique_ptr<Context>, kChannels> ctx_;
  unsigned current_ = 0;
};

// ---- rgb14 / rgbnir14 ----

// The colour of the previous point predicts each byte; green and blue also follow red's change.
struct RgbModels {
  SymbolModel used{128};
  std::array<SymbolModel, 6> diff{SymbolModel(256), SymbolModel(256), SymbolModel(256),
                                  SymbolModel(256), SymbolModel(256), SymbolModel(256)};
};
struct NirModels {
  SymbolModel used{4};
  std::array<SymbolModel, 2> diff{SymbolModel(256), SymbolModel(256)};
};

std::uint32_t clamp_byte(std::int32_t v) { return v < 0 ? 0u : v > 255 ? 255u : static_cast<std::uint32_t>(v); }

void decode_rgb(ArithmeticDecoder& d, RgbModels& m, const std::uint16_t* last, std::uint16_t* rgb) {
  const std::uint32_t used = d.decode_symbol(m.used);
  auto lo = [](std::uint32_t v) { return static_cast<std::int32_t>(v & 0xFF); };
  auto hi = [](std::uint32_t v) { return static_cast<std::int32_t>(v >> 8); };
  std::uint32_t red = (used & 1) ? (d.decode_symbol(m.diff[0]) + lo(last[0])) & 0xFF : lo(last[0]);
  red |= (used & 2) ? ((d.decode_symbol(m.diff[1]) + hi(last[0])) & 0xFF) << 8 : last[0] & 0xFF00u;
  rgb[0] = static_cast<std::uint16_t>(red);
  if (!(used & (1u << 6))) {  // a grey value: all three channels equal
    rgb[1] = rgb[2] = rgb[0];
    return;
  }
  std::int32_t delta = lo(red) - lo(last[0]);
  std::uint32_t green = (used & 4) ? (d.decode_symbol(m.diff[2]) + clamp_byte(delta + lo(last[1]))) & 0xFF : lo(last[1]);
  std::uint32_t blue = lo(last[2]);
  if (used & 16) {
    const std::int32_t avg = (delta + lo(green) - lo(last[1])) / 2;
    blue = (d.decode_symbol(m.diff[4]) + clamp_byte(avg + lo(last[2]))) & 0xFF;
  }
  delta = hi(red) - hi(last[0]);
  green |= (used & 8) ? ((d.decode_symbol(m.diff[3]) + clamp_byte(delta + hi(last[1]))) & 0xFF) << 8 : last[1] & 0xFF00u;
  if (used & 32) {
    const std::int32_t avg = (delta + hi(green) - hi(last[1])) / 2;
    blue |= ((d.decode_symbol(m.diff[5]) + clamp_byte(avg + hi(last[2]))) & 0xFF) << 8;
  } else {
    blue |= last[2] & 0xFF00u;
  }
  rgb[1] = static_cast<std::uint16_t>(green);
  rgb[2] = static_cast<std::uint16_t>(blue);
}

std::uint16_t decode_nir(ArithmeticDecoder& d, NirModels& m, std::uint16_t last) {
  const std::uint32_t used = d.decode_symbol(m.used);
  std::uint32_t v = (used & 1) ? (d.decode_symbol(m.diff[0]) + (last & 0xFFu)) & 0xFF : last & 0xFFu;
  v |= (used & 2) ? ((d.decode_symbol(m.diff[1]) + (last >> 8)) & 0xFF) << 8 : last & 0xFF00u;
  return static_cast<std::uint16_t>(v);
}

// The context of the other items follows the point14 channel. On a switch to a channel seen before, the
// reference encoder keeps predicting from (and updating) the previous channel's last value while using the
// new channel's models; the decoder must do the same to stay in step.
class ColorDecoder {
 public:
  ColorDecoder(const std::string& path, bool nir, const Layer& rgb_layer, const Layer* nir_layer) : nir_(nir) {
    rgb_changed_ = open_layer(rgb_dec_, rgb_layer, path);
    if (nir) nir_changed_ = open_layer(nir_dec_, *nir_layer, path);
  }

  void start(const std::uint8_t* raw, unsigned channel) {
    std::uint16_t first[4] = {load16(raw), load16(raw + 2), load16(raw + 4), nir_ ? load16(raw + 6) : std::uint16_t{0}};
    current_ = channel;
    init_context(channel, first);
  }

  void decode(std::uint8_t* out, unsigned channel) {
    std::uint16_t* last = ctx_[current_].last;
    if (channel != current_) {
      current_ = channel;
      if (!ctx_[channel].used) {
        init_context(channel, last);
        last = ctx_[channel].last;
      }
    }
    Context& c = ctx_[current_];
    if (rgb_changed_) {
      std::uint16_t now[3];
      decode_rgb(rgb_dec_, *c.rgb, last, now);
      std::memcpy(last, now, sizeof now);
    }
    if (nir_changed_) last[3] = decode_nir(nir_dec_, *c.nir, last[3]);
    store16(out, last[0]);
    store16(out + 2, last[1]);
    store16(out + 4, last[2]);
    if (nir_) store16(out + 6, last[3]);
  }

 private:
  struct Context {
    bool used = false;
    std::uint16_t last[4] = {};
    std::optional<RgbModels> rgb;
    std::optional<NirModels> nir;
  };

  void init_context(unsigned channel, const std::uint16_t* from) {
    Context& c = ctx_[channel];
    std::memcpy(c.last, from, sizeof c.last);
    if (rgb_changed_) c.rgb.emplace();
    if (nir_changed_) c.nir.emplace();
    c.used = true;
  }

  bool nir_;
  ArithmeticDecoder rgb_dec_, nir_dec_;
  bool rgb_changed_ = false, nir_changed_ = false;
  std::array<Context, kChannels> ctx_;
  unsigned current_ = 0;
};

// ---- byte14 ----

// Each extra byte is its own layer, predicted by the same byte of the previous point.
class ExtraBytesDecoder {
 public:
  ExtraBytesDecoder(const std::string& path, const Layer* layers, std::size_t count)
      : count_(count), dec_(count), changed_(count) {
    for (std::size_t i = 0; i < count; ++i) changed_[i] = open_layer(dec_[i], layers[i], path);
  }

  void start(const std::uint8_t* raw, unsigned channel) {
    current_ = channel;
    init_context(channel, raw);
  }

  void decode(std::uint8_t* out, unsigned channel) {
    std::uint8_t* last = ctx_[current_].last.data();
    if (channel != current_) {  // same rule as ColorDecoder
      current_ = channel;
      if (!ctx_[channel].used) {
        init_context(channel, last);
        last = ctx_[channel].last.data();
      }
    }
    Context& c = ctx_[current_];
    for (std::size_t i = 0; i < count_; ++i) {
      if (changed_[i]) last[i] = static_cast<std::uint8_t>(last[i] + dec_[i].decode_symbol(*c.models[i]));
      out[i] = last[i];
    }
  }

 private:
  struct Context {
    bool used = false;
    std::vector<std::uint8_t> last;
    std::vector<std::optional<SymbolModel>> models;
  };

  void init_context(unsigned channel, const std::uint8_t* from) {
    Context& c = ctx_[channel];
    c.last.assign(from, from + count_);
    c.models.resize(count_);
    for (std::size_t i = 0; i < count_; ++i)
      if (changed_[i]) c.models[i].emplace(256);
    c.used = true;
  }

  std::size_t count_;
  std::vector<ArithmeticDecoder> dec_;
  std::vector<char> changed_;
  std::array<Context, kChannels> ctx_;
  unsigned current_ = 0;
};

// The item list of a layered chunk, checked against the record length.
struct LayeredItems {
  bool rgb = false, nir = false;
  std::uint32_t color_offset = 0, color_size = 0;
  std::uint32_t extra_offset = 0, extra_count = 0;
};

LayeredItems check_items(const std::string& path, const LazVlr& vlr, std::uint16_t record_length) {
  const std::string where = path + ": LAZ item list (laszip encoded VLR): ";
  if (vlr.items.empty() || vlr.items[0].type != kItemPoint14)
    throw Error(where + "a layered chunk (compressor 3) must start with item point14 (type 10)");
  LayeredItems li;
  std::uint32_t offset = 0;
  for (std::size_t i = 0; i < vlr.items.size(); ++i) {
    const auto& it = vlr.items[i];
    const std::string name = "item " + num(i) + " (type " + num(it.type) + ", size " + num(it.size) + ", version " + num(it.version) + ")";
    if (it.type == kItemWavePacket14)
      throw Error(where + name + ": wave packets (point formats 9 and 10) are not supported");
    if (it.version != 3)
      throw Error(where + name + ": version " + num(it.version) + " is not supported for layered chunks (only version 3)");
    switch (it.type) {
      case kItemPoint14:
        if (i != 0 || it.size != kPoint14Size) throw Error(where + name + ": point14 must be the first item, with 30 bytes");
        break;
      case kItemRgb14:
      case kItemRgbNir14: {
        const bool nir = it.type == kItemRgbNir14;
        if (li.color_size != 0 || li.extra_count != 0 || it.size != (nir ? 8u : 6u))
          throw Error(where + name + ": expected one colour item of " + (nir ? "8" : "6") + " bytes, right after point14");
        li.rgb = true;
        li.nir = nir;
        li.color_offset = offset;
        li.color_size = it.size;
        break;
      }
      case kItemByte14:
        if (li.extra_count != 0 || it.size == 0) throw Error(where + name + ": expected one byte14 item with at least 1 byte");
        li.extra_offset = offset;
        li.extra_count = it.size;
        break;
      default:
        throw Error(where + name + ": this item type cannot be part of a layered chunk");
    }
    offset += it.size;
  }
  if (offset != record_length)
    throw Error(where + "the items add up to " + num(offset) + " bytes but the point record length is " + num(record_length));
  return li;
}

}  // namespace

void decode_layered_chunk(const std::string& path, const LazVlr& vlr, const std::uint8_t* chunk, std::size_t chunk_bytes,
                          std::uint64_t chunk_file_offset, std::uint32_t points, std::uint16_t record_length, std::uint8_t* out) {
  const LayeredItems items = check_items(path, vlr, record_length);
  if (points == 0) return;
  const std::string where = path + ": LAZ chunk at byte " + num(chunk_file_offset) + ": ";

  // Header: raw first point, point count, one size per layer.
  const std::size_t layer_count = kPoint14Layers + (items.rgb ? 1 : 0) + (items.nir ? 1 : 0) + items.extra_count;
  const std::size_t header = std::size_t{record_length} + 4 + 4 * layer_count;
  if (chunk_bytes < header)
    throw Error(where + "it has " + num(chunk_bytes) + " bytes, less than the " + num(header) +
                " of its first point, point count and " + num(layer_count) + " layer sizes");
  std::memcpy(out, chunk, record_length);
  const std::uint32_t count = load32(chunk + record_length);
  if (count != points)
    throw Error(where + "it says it holds " + num(count) + " points (field at byte " + num(chunk_file_offset + record_length) +
                ") but the chunk table gives " + num(points));

  std::vector<Layer> layers(layer_count);
  std::uint64_t pos = header;
  for (std::size_t i = 0; i < layer_count; ++i) {
    const std::uint64_t size_at = record_length + 4 + 4 * i;
    const std::uint32_t size = load32(chunk + size_at);
    if (pos + size > chunk_bytes) {
      std::string name = i < kPoint14Layers ? kPoint14LayerNames[i]
                         : (items.rgb && i == kPoint14Layers) ? "RGB"
                         : (items.nir && i == kPoint14Layers + 1) ? "NIR"
                                                                  : "extra byte " + num(i - kPoint14Layers - (items.rgb ? 1 : 0) - (items.nir ? 1 : 0));
      throw Error(where + "layer '" + name + "' of " + num(size) + " bytes (size at byte " + num(chunk_file_offset + size_at) +
                  ") would start at byte " + num(chunk_file_offset + pos) + " and run past the chunk's end at byte " +
                  num(chunk_file_offset + chunk_bytes));
    }
    layers[i] = {chunk + pos, size, chunk_file_offset + pos};
    pos += size;
  }
  if (points == 1) return;
  // Every point after the first needs this layer: it says which fields changed.
  if (layers[kLayerReturnsXY].size == 0)
    throw Error(where + "the " + kPoint14LayerNames[kLayerReturnsXY] + " layer is empty (size at byte " +
                num(chunk_file_offset + record_length + 4) + ") but the chunk has " + num(points) + " points");

  Point14Decoder point(path, layers.data());
  point.start(chunk);
  std::optional<ColorDecoder> color;
  std::size_t next_layer = kPoint14Layers;
  if (items.rgb) {
    color.emplace(path, items.nir, layers[next_layer], items.nir ? &layers[next_layer + 1] : nullptr);
    color->start(chunk + items.color_offset, point.channel());
    next_layer += items.nir ? 2 : 1;
  }
  std::optional<ExtraBytesDecoder> extra;
  if (items.extra_count != 0) {
    extra.emplace(path, &layers[next_layer], items.extra_count);
    extra->start(chunk + items.extra_offset, point.channel());
  }

  for (std::uint32_t i = 1; i < points; ++i) {
    std::uint8_t* rec = out + std::size_t{i} * record_length;
    point.decode(rec);
    if (color) color->decode(rec + items.color_offset, point.channel());
    if (extra) extra->decode(rec + items.extra_offset, point.channel());
  }
}

}  // namespace tinopt::laz
