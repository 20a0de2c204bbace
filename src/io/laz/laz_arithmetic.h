// LAZ entropy decoding: the adaptive range decoder of LASzip with its binary and multi-symbol models.
//
// The coder keeps a 32-bit interval [0, length) and a 32-bit `value` read big-endian from the stream; each
// decoded symbol narrows the interval by the model's probability, and bytes are shifted in whenever the
// length drops below 2^24. Models adapt their counts every few symbols (the update cycle grows to a cap).
#pragma once
#include <cstdint>
#include <string>
#include <vector>

namespace tinopt::laz {

class ArithmeticEncoder;

// Adaptive probability of a 0 bit, kept as a 13-bit fixed-point fraction.
class BitModel {
 public:
  BitModel();
  void reset();

 private:
  friend class ArithmeticDecoder;
  friend class ArithmeticEncoder;  // test-only encoder (tests/io/laz_test_encoder.h), shares the adaptation
  void adapt();
  std::uint32_t p0_ = 0;        // P(bit = 0) * 2^13
  std::uint32_t zeros_ = 0;     // zeros seen (halved with total_ when total_ grows too large)
  std::uint32_t total_ = 0;     // bits seen
  std::uint32_t cycle_ = 0;     // bits between adaptations
  std::uint32_t countdown_ = 0; // bits left until the next adaptation
};

// Adaptive distribution over `symbols` symbols (2..2048): a 15-bit cumulative table plus, for more than
// 16 symbols, a coarse lookup table that narrows the search for the decoded symbol.
class SymbolModel {
 public:
  explicit SymbolModel(std::uint32_t symbols);
  void reset();
  std::uint32_t symbols() const { return symbols_; }

 private:
  friend class ArithmeticDecoder;
  friend class ArithmeticEncoder;  // test-only encoder (tests/io/laz_test_encoder.h), shares the adaptation
  void adapt();
  std::uint32_t symbols_ = 0;
  std::uint32_t total_ = 0;
  std::uint32_t cycle_ = 0;
  std::uint32_t countdown_ = 0;
  std::uint32_t lookup_shift_ = 0;  // cumulative value >> lookup_shift_ indexes lookup_
  std::uint32_t lookup_size_ = 0;   // 0: no lookup table, plain bisection
  std::vector<std::uint32_t> cumulative_;  // symbols_ entries, cumulative_[0] == 0
  std::vector<std::uint32_t> counts_;
  std::vector<std::uint32_t> lookup_;      // lookup_size_ + 2 entries
};

class ArithmeticDecoder {
 public:
  static constexpr std::uint32_t kMinLength = 0x01000000u;  // renormalise below 2^24
  static constexpr std::uint32_t kMaxLength = 0xFFFFFFFFu;

  // Decodes from [begin, end). `file_offset` is the byte offset of `begin` in the file and `path` the file
  // name, both only for error messages. Reading past `end` throws tinopt::Error.
  ArithmeticDecoder(const std::uint8_t* begin, const std::uint8_t* end, std::uint64_t file_offset, const std::string& path);
  ArithmeticDecoder();  // empty; init() later
  // read_initial_bytes = false sets up a decoder for an empty stream (a layer with no bytes) without reading.
  void init(const std::uint8_t* begin, const std::uint8_t* end, std::uint64_t file_offset, const std::string& path,
            bool read_initial_bytes = true);

  std::uint32_t decode_bit(BitModel& m) {
    const std::uint32_t x = m.p0_ * (length_ >> 13);
    const std::uint32_t bit = value_ >= x ? 1u : 0u;
    if (bit == 0) {
      length_ = x;
      ++m.zeros_;
    } else {
      value_ -= x;
      length_ -= x;
    }
    if (length_ < kMinLength) renormalize();
    if (--m.countdown_ == 0) m.adapt();
    return bit;
  }

  std::uint32_t decode_symbol(SymbolModel& m) {
    std::uint32_t sym, low, high = length_;
    const std::uint32_t* cum = m.cumulative_.data();
    length_ >>= 15;
    if (m.lookup_size_ != 0) {
      const std::uint32_t target = value_ / length_;
      std::uint32_t t = target >> m.lookup_shift_;
      if (t > m.lookup_size_) t = m.lookup_size_;  // only corrupt input gets here; keeps the lookup in bounds
      sym = m.lookup_[t];
      std::uint32_t n = m.lookup_[t + 1] + 1;
      while (n > sym + 1) {  // bisect inside the lookup bucket
        const std::uint32_t mid = (sym + n) >> 1;
        if (cum[mid] > target) n = mid; else sym = mid;
      }
      low = cum[sym] * length_;
      if (sym + 1 != m.symbols_) high = cum[sym + 1] * length_;
    } else {
      sym = 0;
      low = 0;
      std::uint32_t n = m.symbols_, mid = n >> 1;
      do {
        const std::uint32_t z = length_ * cum[mid];
        if (z > value_) { n = mid; high = z; } else { sym = mid; low = z; }
      } while ((mid = (sym + n) >> 1) != sym);
    }
    value_ -= low;
    length_ = high - low;
    if (length_ < kMinLength) renormalize();
    ++m.counts_[sym];
    if (--m.countdown_ == 0) m.adapt();
    return sym;
  }

  std::uint32_t read_bit() { return read_raw(1); }
  std::uint32_t read_bits(std::uint32_t bits);  // raw bits, up to 32
  std::uint8_t read_byte() { return static_cast<std::uint8_t>(read_raw(8)); }
  std::uint16_t read_short() { return static_cast<std::uint16_t>(read_raw(16)); }
  std::uint32_t read_int();
  std::uint64_t read_int64();

  // Bytes consumed so far (the initial 4 included); for tests and diagnostics.
  std::size_t bytes_read() const { return static_cast<std::size_t>(pos_ - begin_); }

 private:
  // A raw (equiprobable) field of up to 16 bits.
  std::uint32_t read_raw(std::uint32_t bits) {
    length_ >>= bits;
    const std::uint32_t sym = value_ / length_;
    value_ -= length_ * sym;
    if (length_ < kMinLength) renormalize();
    return sym;
  }
  void renormalize() {
    do {
      value_ = (value_ << 8) | next_byte();
    } while ((length_ <<= 8) < kMinLength);
  }
  std::uint32_t next_byte() {
    if (pos_ == end_) [[unlikely]] overrun();
    return *pos_++;
  }
  [[noreturn]] void overrun() const;

  const std::uint8_t* begin_ = nullptr;
  const std::uint8_t* pos_ = nullptr;
  const std::uint8_t* end_ = nullptr;
  std::uint32_t value_ = 0;
  std::uint32_t length_ = kMaxLength;
  std::uint64_t file_offset_ = 0;
  std::string path_;
};

}  // namespace tinopt::laz
