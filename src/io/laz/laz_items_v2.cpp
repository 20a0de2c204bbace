// The version-2 item decoders of point-wise LAZ chunks and the per-chunk driver that runs them.
#include "io/laz/laz_items_v2.h"

#include <cstring>

#include "core/error.h"

namespace tinopt::laz {
namespace {

// Context of a return: (number of returns n, return number r) -> one of 16 classes; single returns,
// first and last of few returns get their own, the rest share (values for invalid r > n kept consistent).
constexpr std::uint8_t kReturnClass[8][8] = {
    {15, 14, 13, 12, 11, 10, 9, 8},   {14, 0, 1, 3, 6, 10, 10, 9},    {13, 1, 2, 4, 7, 11, 11, 10},
    {12, 3, 4, 5, 8, 12, 12, 11},     {11, 6, 7, 8, 9, 13, 13, 12},   {10, 10, 11, 12, 13, 14, 14, 13},
    {9, 10, 11, 12, 13, 14, 15, 14},  {8, 9, 10, 11, 12, 13, 14, 15}};

// Height context: how far the return is from the last one, |n - r|, so that z predicts from a similar level.
constexpr std::uint8_t return_level(unsigned n, unsigned r) { return static_cast<std::uint8_t>(n > r ? n - r : r - n); }

std::uint8_t fold(std::int32_t v) { return static_cast<std::uint8_t>(v); }  // wrap into a byte, as the encoder did
std::int32_t clamp_byte(std::int32_t v) { return v <= 0 ? 0 : v >= 255 ? 255 : v; }

template <class T>
T load(const std::uint8_t* p) {
  T v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
template <class T>
void store(std::uint8_t* p, T v) {
  std::memcpy(p, &v, sizeof v);
}

// Two's-complement product without signed overflow.
std::int32_t wrap_mul(std::int32_t a, std::int32_t b) {
  return static_cast<std::int32_t>(static_cast<std::uint32_t>(a) * static_cast<std::uint32_t>(b));
}
std::int32_t wrap_add(std::int32_t a, std::int32_t b) {
  return static_cast<std::int32_t>(static_cast<std::uint32_t>(a) + static_cast<std::uint32_t>(b));
}

constexpr std::uint32_t kGpsMulti = 500;          // largest step multiple coded by symbol
constexpr std::int32_t kGpsMultiMinus = -10;      // most negative multiple coded by symbol
constexpr std::uint32_t kGpsUnchanged = kGpsMulti - kGpsMultiMinus + 1;  // 511: same time as before
constexpr std::uint32_t kGpsFull = kGpsMulti - kGpsMultiMinus + 2;       // 512: a new time sequence
constexpr std::uint32_t kGpsSymbols = kGpsMulti - kGpsMultiMinus + 6;    // 513-515 switch sequence

}  // namespace

// ---- point10 -------------------------------------------------------------------------------------------

Point10Decoder::Point10Decoder()
    : changed_(64),
      scan_angle_{SymbolModel(256), SymbolModel(256)},
      intensity_(16, 4),
      source_(16),
      dx_(32, 2),
      dy_(32, 22),
      z_(32, 20) {}

void Point10Decoder::init(const std::uint8_t* first) {
  for (int i = 0; i < 16; ++i) {
    dx_median_[i].reset();
    dy_median_[i].reset();
    last_intensity_[i] = 0;
  }
  for (std::int32_t& z : last_z_) z = 0;
  changed_.reset();
  scan_angle_[0].reset();
  scan_angle_[1].reset();
  intensity_.init();
  source_.init();
  dx_.init();
  dy_.init();
  z_.init();
  ++epoch_;  // every keyed model is stale now
  std::memcpy(last_, first, 20);
  last_[12] = last_[13] = 0;  // the intensity is predicted per return class, never from the raw first point
}

SymbolModel& Point10Decoder::lazy_model(std::array<std::unique_ptr<SymbolModel>, 256>& models,
                                        std::array<std::uint32_t, 256>& epoch, std::uint8_t key) {
  std::unique_ptr<SymbolModel>& m = models[key];
  if (!m)
    m = std::make_unique<SymbolModel>(256);
  else if (epoch[key] != epoch_)
    m->reset();
  epoch[key] = epoch_;
  return *m;
}

void Point10Decoder::decode(ArithmeticDecoder& dec, std::uint8_t* out) {
  // Bits 5..0: flags byte, intensity, classification, scan angle, user data, point source changed.
  const std::uint32_t changed = dec.decode_symbol(changed_);
  if (changed & 32) last_[14] = static_cast<std::uint8_t>(dec.decode_symbol(lazy_model(flags_, flags_epoch_, last_[14])));
  const unsigned r = last_[14] & 7u, n = (last_[14] >> 3) & 7u;
  const unsigned m = kReturnClass[n][r], l = return_level(n, r);
  std::uint16_t intensity = last_intensity_[m];
  if (changed & 16) {
    intensity = static_cast<std::uint16_t>(intensity_.decompress(dec, last_intensity_[m], m < 3 ? m : 3));
    last_intensity_[m] = intensity;
  }
  store(last_ + 12, intensity);
  if (changed & 8) last_[15] = static_cast<std::uint8_t>(dec.decode_symbol(lazy_model(class_, class_epoch_, last_[15])));
  if (changed & 4) {
    const std::uint32_t delta = dec.decode_symbol(scan_angle_[(last_[14] >> 6) & 1u]);
    last_[16] = fold(static_cast<std::int32_t>(delta + last_[16]));
  }
  if (changed & 2) last_[17] = static_cast<std::uint8_t>(dec.decode_symbol(lazy_model(user_, user_epoch_, last_[17])));
  if (changed & 1) store(last_ + 18, static_cast<std::uint16_t>(source_.decompress(dec, load<std::uint16_t>(last_ + 18))));

  // x and y: difference to the last point, predicted by the median of recent differences of this return class.
  const std::uint32_t single = n == 1 ? 1u : 0u;
  const std::int32_t ddx = dx_.decompress(dec, dx_median_[m].get(), single);
  store(last_, wrap_add(load<std::int32_t>(last_), ddx));
  dx_median_[m].add(ddx);
  // y and z use how many bits x needed (k) as context: a big jump in x suggests one in y and z too.
  const std::uint32_t kx = dx_.k();
  const std::int32_t ddy = dy_.decompress(dec, dy_median_[m].get(), single + (kx < 20 ? (kx & ~1u) : 20u));
  store(last_ + 4, wrap_add(load<std::int32_t>(last_ + 4), ddy));
  dy_median_[m].add(ddy);
  const std::uint32_t kxy = (dx_.k() + dy_.k()) / 2;
  const std::int32_t z = z_.decompress(dec, last_z_[l], single + (kxy < 18 ? (kxy & ~1u) : 18u));
  store(last_ + 8, z);
  last_z_[l] = z;
  std::memcpy(out, last_, 20);
}

// ---- gpstime11 -----------------------------------------------------------------------------------------

GpsTime11Decoder::GpsTime11Decoder() : multi_(kGpsSymbols), zero_step_(6), ic_(32, 9) {}

void GpsTime11Decoder::init(const std::uint8_t* first) {
  for (int i = 0; i < 4; ++i) time_[i] = 0, step_[i] = 0, extreme_[i] = 0;
  last_ = next_ = 0;
  multi_.reset();
  zero_step_.reset();
  ic_.init();
  std::memcpy(&time_[0], first, 8);
}

void GpsTime11Decoder::decode(ArithmeticDecoder& dec, std::uint8_t* out) {
  // The time is handled as the integer of its IEEE bits: steps between pulses are then near-constant integers.
  const auto full_time = [&] {  // a new sequence: high 32 bits predicted from the current one, low 32 raw
    next_ = (next_ + 1) & 3;
    const std::int32_t high = ic_.decompress(dec, static_cast<std::int32_t>(time_[last_] >> 32), 8);
    time_[next_] = (static_cast<std::uint64_t>(static_cast<std::uint32_t>(high)) << 32) | dec.read_int();
    last_ = next_;
    step_[last_] = 0;
    extreme_[last_] = 0;
  };
  const auto add = [&](std::int32_t d) { time_[last_] += static_cast<std::uint64_t>(static_cast<std::int64_t>(d)); };
  // An unusual step becomes the new typical step once it has repeated a few times.
  const auto maybe_adopt = [&](std::int32_t d) {
    if (++extreme_[last_] > 3) {
      step_[last_] = d;
      extreme_[last_] = 0;
    }
  };
  for (;;) {
    if (step_[last_] == 0) {
      const std::uint32_t s = dec.decode_symbol(zero_step_);
      if (s == 1) {
        const std::int32_t d = ic_.decompress(dec, 0, 0);
        step_[last_] = d;
        add(d);
        extreme_[last_] = 0;
      } else if (s == 2) {
        full_time();
      } else if (s > 2) {
        last_ = (last_ + s - 2) & 3;  // switch sequence, then decode this point's time in it
        continue;
      }
    } else {
      const std::uint32_t s = dec.decode_symbol(multi_);
      const std::int32_t step = step_[last_];
      if (s == 1) {
        add(ic_.decompress(dec, step, 1));
        extreme_[last_] = 0;
      } else if (s < kGpsUnchanged) {
        std::int32_t d;
        if (s == 0) {
          d = ic_.decompress(dec, 0, 7);
          maybe_adopt(d);
        } else if (s < kGpsMulti) {
          d = ic_.decompress(dec, wrap_mul(static_cast<std::int32_t>(s), step), s < 10 ? 2 : 3);
        } else if (s == kGpsMulti) {
          d = ic_.decompress(dec, wrap_mul(static_cast<std::int32_t>(kGpsMulti), step), 4);
          maybe_adopt(d);
        } else {
          const std::int32_t multiple = static_cast<std::int32_t>(kGpsMulti) - static_cast<std::int32_t>(s);  // -1..-10
          if (multiple > kGpsMultiMinus) {
            d = ic_.decompress(dec, wrap_mul(multiple, step), 5);
          } else {
            d = ic_.decompress(dec, wrap_mul(kGpsMultiMinus, step), 6);
            maybe_adopt(d);
          }
        }
        add(d);
      } else if (s == kGpsFull) {
        full_time();
      } else if (s > kGpsFull) {
        last_ = (last_ + s - kGpsFull) & 3;
        continue;
      }
    }
    break;
  }
  std::memcpy(out, &time_[last_], 8);
}

// ---- rgb12 ---------------------------------------------------------------------------------------------

Rgb12Decoder::Rgb12Decoder() : used_(128), diff_(6, SymbolModel(256)) {}

void Rgb12Decoder::init(const std::uint8_t* first) {
  used_.reset();
  for (SymbolModel& m : diff_) m.reset();
  std::memcpy(last_, first, 6);
}

void Rgb12Decoder::decode(ArithmeticDecoder& dec, std::uint8_t* out) {
  // Bits 0-5 say which of r lo, r hi, g lo, g hi, b lo, b hi changed; bit 6 whether g and b differ from r.
  const std::uint32_t used = dec.decode_symbol(used_);
  const auto byte_of = [](std::uint16_t v, int hi) -> std::int32_t { return hi ? v >> 8 : v & 0xFF; };
  std::uint16_t rgb[3];
  std::int32_t part[3][2];
  for (int hi = 0; hi < 2; ++hi) {
    const std::int32_t last_r = byte_of(last_[0], hi);
    part[0][hi] = (used & (1u << hi)) ? fold(static_cast<std::int32_t>(dec.decode_symbol(diff_[hi])) + last_r) : last_r;
  }
  if (used & 64) {
    // g and b are predicted from the last g and b moved by how much r (and then g) moved.
    for (int hi = 0; hi < 2; ++hi) {
      std::int32_t diff = part[0][hi] - byte_of(last_[0], hi);
      const std::int32_t last_g = byte_of(last_[1], hi);
      part[1][hi] = (used & (1u << (2 + hi)))
                        ? fold(static_cast<std::int32_t>(dec.decode_symbol(diff_[2 + hi])) + clamp_byte(diff + last_g))
                        : last_g;
      const std::int32_t last_b = byte_of(last_[2], hi);
      if (used & (1u << (4 + hi))) {
        diff = (diff + (part[1][hi] - last_g)) / 2;
        part[2][hi] = fold(static_cast<std::int32_t>(dec.decode_symbol(diff_[4 + hi])) + clamp_byte(diff + last_b));
      } else {
        part[2][hi] = last_b;
      }
    }
    for (int c = 0; c < 3; ++c) rgb[c] = static_cast<std::uint16_t>(part[c][0] | (part[c][1] << 8));
  } else {
    rgb[0] = rgb[1] = rgb[2] = static_cast<std::uint16_t>(part[0][0] | (part[0][1] << 8));
  }
  std::memcpy(last_, rgb, 6);
  std::memcpy(out, rgb, 6);
}

// ---- byte ----------------------------------------------------------------------------------------------

BytesDecoder::BytesDecoder(std::size_t n) : last_(n), models_(n, SymbolModel(256)) {}

void BytesDecoder::init(const std::uint8_t* first) {
  for (SymbolModel& m : models_) m.reset();
  std::memcpy(last_.data(), first, last_.size());
}

void BytesDecoder::decode(ArithmeticDecoder& dec, std::uint8_t* out) {
  for (std::size_t i = 0; i < last_.size(); ++i) last_[i] = fold(static_cast<std::int32_t>(last_[i] + dec.decode_symbol(models_[i])));
  std::memcpy(out, last_.data(), last_.size());
}

// ---- chunk driver --------------------------------------------------------------------------------------

PointwiseChunkDecoder::PointwiseChunkDecoder(const LazVlr& vlr) {
  std::uint32_t offset = 0;
  for (const LazItem& item : vlr.items) {
    Slot s{item.type, static_cast<std::uint16_t>(offset), 0};
    if (item.version != 2) throw Error("LAZ item " + laz_item_name(item.type) + " version " + std::to_string(item.version) + " is not supported");
    switch (item.type) {
      case kItemPoint10:
        s.index = static_cast<std::uint16_t>(point10_.size());
        point10_.emplace_back();
        break;
      case kItemGpsTime11:
        s.index = static_cast<std::uint16_t>(gps_.size());
        gps_.emplace_back();
        break;
      case kItemRgb12:
        s.index = static_cast<std::uint16_t>(rgb_.size());
        rgb_.emplace_back();
        break;
      case kItemByte:
        s.index = static_cast<std::uint16_t>(bytes_.size());
        bytes_.emplace_back(item.size);
        break;
      default:
        throw Error("LAZ item " + laz_item_name(item.type) + " is not supported in point-wise chunks");
    }
    slots_.push_back(s);
    offset += item.size;
  }
  if (offset > 0xFFFF) throw Error("LAZ items cover more than 65535 bytes");
  record_length_ = static_cast<std::uint16_t>(offset);
}

void PointwiseChunkDecoder::decode_chunk(const std::string& path, const std::uint8_t* chunk, std::size_t bytes,
                                         std::uint64_t file_offset, std::uint64_t points, std::uint16_t record_length,
                                         std::uint8_t* out) {
  if (record_length != record_length_)
    throw Error(path + ": LAZ items cover " + std::to_string(record_length_) + " bytes but records have " +
                std::to_string(record_length));
  if (points == 0) return;
  if (bytes < record_length)
    throw Error(path + ": byte " + std::to_string(file_offset) + ": LAZ chunk of " + std::to_string(bytes) +
                " bytes cannot hold its first (uncompressed) record of " + std::to_string(record_length) + " bytes");
  std::memcpy(out, chunk, record_length);
  for (const Slot& s : slots_) {
    const std::uint8_t* first = out + s.offset;
    switch (s.type) {
      case kItemPoint10: point10_[s.index].init(first); break;
      case kItemGpsTime11: gps_[s.index].init(first); break;
      case kItemRgb12: rgb_[s.index].init(first); break;
      default: bytes_[s.index].init(first); break;
    }
  }
  if (points == 1) return;  // no arithmetic stream is needed
  dec_.init(chunk + record_length, chunk + bytes, file_offset + record_length, path);
  std::uint8_t* rec = out;
  for (std::uint64_t i = 1; i < points; ++i) {
    rec += record_length;
    for (const Slot& s : slots_) {
      std::uint8_t* p = rec + s.offset;
      switch (s.type) {
        case kItemPoint10: point10_[s.index].decode(dec_, p); break;
        case kItemGpsTime11: gps_[s.index].decode(dec_, p); break;
        case kItemRgb12: rgb_[s.index].decode(dec_, p); break;
        default: bytes_[s.index].decode(dec_, p); break;
      }
    }
  }
}

}  // namespace tinopt::laz
