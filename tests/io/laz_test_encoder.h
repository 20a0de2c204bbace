// A minimal LAZ arithmetic encoder for tests and benchmarks: it writes chunk tables and hand-made streams so
// that multi-chunk files and corrupt tables can be built in memory. It mirrors the decoder's models exactly.
#pragma once
#include <algorithm>
#include <cstdint>
#include <cstring>
#include <vector>

#include "io/laz/laz_arithmetic.h"

namespace tinopt::laz {

class ArithmeticEncoder {
 public:
  void encode_bit(BitModel& m, std::uint32_t bit) {
    const std::uint32_t x = m.p0_ * (length_ >> 13);
    if (bit == 0) {
      length_ = x;
      ++m.zeros_;
    } else {
      add(x);
      length_ -= x;
    }
    if (length_ < ArithmeticDecoder::kMinLength) renormalize();
    if (--m.countdown_ == 0) m.adapt();
  }
  void encode_symbol(SymbolModel& m, std::uint32_t sym) {
    const std::uint32_t unit = length_ >> 15;
    const std::uint32_t low = m.cumulative_[sym] * unit;
    add(low);
    length_ = sym + 1 == m.symbols_ ? length_ - low : m.cumulative_[sym + 1] * unit - low;
    if (length_ < ArithmeticDecoder::kMinLength) renormalize();
    ++m.counts_[sym];
    if (--m.countdown_ == 0) m.adapt();
  }
  void write_bits(std::uint32_t bits, std::uint32_t value) {
    if (bits > 19) {  // as the decoder: low 16 first
      write_bits(16, value & 0xFFFF);
      value >>= 16;
      bits -= 16;
    }
    length_ >>= bits;
    add(value * length_);
    if (length_ < ArithmeticDecoder::kMinLength) renormalize();
  }
  void write_int(std::uint32_t v) {
    write_bits(16, v & 0xFFFF);
    write_bits(16, v >> 16);
  }
  // Flushes all of `base`: the decoder, always 4 bytes ahead, then ends exactly at the last byte.
  std::vector<std::uint8_t> finish() {
    for (int i = 0; i < 4; ++i) {
      out_.push_back(static_cast<std::uint8_t>(base_ >> 24));
      base_ <<= 8;
    }
    return out_;
  }

 private:
  void add(std::uint32_t x) {
    const std::uint32_t before = base_;
    base_ += x;
    if (base_ < before)  // carry into the bytes already written
      for (std::size_t i = out_.size(); i-- > 0;) {
        if (++out_[i] != 0) break;
      }
  }
  void renormalize() {
    do {
      out_.push_back(static_cast<std::uint8_t>(base_ >> 24));
      base_ <<= 8;
    } while ((length_ <<= 8) < ArithmeticDecoder::kMinLength);
  }
  std::vector<std::uint8_t> out_;
  std::uint32_t base_ = 0;
  std::uint32_t length_ = ArithmeticDecoder::kMaxLength;
};

// The encoding side of IntegerDecompressor (same parameters, same models).
class IntegerEncoder {
 public:
  explicit IntegerEncoder(std::uint32_t bits = 16, std::uint32_t contexts = 1, std::uint32_t bits_high = 8)
      : bits_high_(bits_high) {
    if (bits != 0 && bits < 32) {
      corr_bits_ = bits;
      corr_range_ = 1u << bits;
      corr_min_ = -static_cast<std::int32_t>(corr_range_ / 2);
      corr_max_ = corr_min_ + static_cast<std::int32_t>(corr_range_ - 1);
    } else {
      corr_bits_ = 32;
      corr_range_ = 0;
      corr_min_ = INT32_MIN;
      corr_max_ = INT32_MAX;
    }
    k_models_.assign(contexts, SymbolModel(corr_bits_ + 1));
    for (std::uint32_t i = 1; i <= corr_bits_; ++i) correctors_.emplace_back(1u << (i <= bits_high_ ? i : bits_high_));
  }
  void compress(ArithmeticEncoder& enc, std::int32_t predicted, std::int32_t real, std::uint32_t context = 0) {
    std::int32_t c = static_cast<std::int32_t>(static_cast<std::uint32_t>(real) - static_cast<std::uint32_t>(predicted));
    if (c < corr_min_)
      c = static_cast<std::int32_t>(static_cast<std::uint32_t>(c) + corr_range_);
    else if (c > corr_max_)
      c = static_cast<std::int32_t>(static_cast<std::uint32_t>(c) - corr_range_);
    const std::uint32_t magnitude = c <= 0 ? 0u - static_cast<std::uint32_t>(c) : static_cast<std::uint32_t>(c) - 1;
    std::uint32_t k = 0;
    for (std::uint32_t m = magnitude; m != 0; m >>= 1) ++k;
    enc.encode_symbol(k_models_[context], k);
    if (k == 0) {
      enc.encode_bit(zero_one_, static_cast<std::uint32_t>(c));
    } else if (k < 32) {
      std::uint32_t u = c < 0 ? static_cast<std::uint32_t>(c) + ((1u << k) - 1) : static_cast<std::uint32_t>(c) - 1;
      if (k <= bits_high_) {
        enc.encode_symbol(correctors_[k - 1], u);
      } else {
        const std::uint32_t low_bits = k - bits_high_;
        enc.encode_symbol(correctors_[k - 1], u >> low_bits);
        enc.write_bits(low_bits, u & ((1u << low_bits) - 1));
      }
    }
  }

 private:
  std::uint32_t bits_high_, corr_bits_ = 0, corr_range_ = 0;
  std::int32_t corr_min_ = 0, corr_max_ = 0;
  std::vector<SymbolModel> k_models_;
  BitModel zero_one_;
  std::vector<SymbolModel> correctors_;
};

// A chunk table as LASzip writes it: version 0, count, then the coded entries (point counts only when
// `points` is non-empty, i.e. variable-size chunks).
inline std::vector<std::uint8_t> encode_chunk_table(const std::vector<std::uint32_t>& bytes,
                                                    const std::vector<std::uint32_t>& points = {}) {
  ArithmeticEncoder enc;
  IntegerEncoder ic(32, 2);
  std::uint32_t prev_points = 0, prev_bytes = 0;
  for (std::size_t i = 0; i < bytes.size(); ++i) {
    if (!points.empty()) {
      ic.compress(enc, static_cast<std::int32_t>(prev_points), static_cast<std::int32_t>(points[i]), 0);
      prev_points = points[i];
    }
    ic.compress(enc, static_cast<std::int32_t>(prev_bytes), static_cast<std::int32_t>(bytes[i]), 1);
    prev_bytes = bytes[i];
  }
  std::vector<std::uint8_t> coded = enc.finish();
  std::vector<std::uint8_t> table(8 + coded.size(), 0);  // version 0, then the count, little-endian
  for (int i = 0; i < 4; ++i) table[4 + i] = static_cast<std::uint8_t>(bytes.size() >> (8 * i));
  std::copy(coded.begin(), coded.end(), table.begin() + 8);
  return table;
}

}  // namespace tinopt::laz
