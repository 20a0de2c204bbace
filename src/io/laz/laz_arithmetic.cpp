// Model adaptation and the raw-bit reads of the LAZ range decoder (the per-symbol paths are inline in the header).
#include "io/laz/laz_arithmetic.h"

#include "core/error.h"

namespace tinopt::laz {
namespace {

constexpr std::uint32_t kBitShift = 13;                  // bit probabilities are 13-bit fractions
constexpr std::uint32_t kBitMaxCount = 1u << kBitShift;  // halve the bit counts beyond this
constexpr std::uint32_t kSymbolShift = 15;               // symbol distributions are 15-bit fractions
constexpr std::uint32_t kSymbolMaxCount = 1u << kSymbolShift;

}  // namespace

BitModel::BitModel() { reset(); }

void BitModel::reset() {
  zeros_ = 1;
  total_ = 2;
  p0_ = 1u << (kBitShift - 1);
  cycle_ = countdown_ = 4;
}

void BitModel::adapt() {
  total_ += cycle_;
  if (total_ > kBitMaxCount) {  // forget old statistics so the model keeps adapting
    total_ = (total_ + 1) >> 1;
    zeros_ = (zeros_ + 1) >> 1;
    if (zeros_ == total_) ++total_;
  }
  const std::uint32_t scale = 0x80000000u / total_;
  p0_ = (zeros_ * scale) >> (31 - kBitShift);
  cycle_ = (5 * cycle_) >> 2;
  if (cycle_ > 64) cycle_ = 64;
  countdown_ = cycle_;
}

SymbolModel::SymbolModel(std::uint32_t symbols) : symbols_(symbols) {
  if (symbols < 2 || symbols > 2048) throw Error("LAZ symbol model with " + std::to_string(symbols) + " symbols (2-2048 allowed)");
  if (symbols > 16) {
    std::uint32_t bits = 3;
    while (symbols > (1u << (bits + 2))) ++bits;
    lookup_size_ = 1u << bits;
    lookup_shift_ = kSymbolShift - bits;
    lookup_.assign(lookup_size_ + 2, 0);
  }
  cumulative_.assign(symbols, 0);
  counts_.assign(symbols, 0);
  reset();
}

void SymbolModel::reset() {
  total_ = 0;
  cycle_ = symbols_;
  for (std::uint32_t& c : counts_) c = 1;
  adapt();
  cycle_ = countdown_ = (symbols_ + 6) >> 1;
}

void SymbolModel::adapt() {
  total_ += cycle_;
  if (total_ > kSymbolMaxCount) {  // halve all counts, keeping every symbol possible
    total_ = 0;
    for (std::uint32_t& c : counts_) {
      c = (c + 1) >> 1;
      total_ += c;
    }
  }
  const std::uint32_t scale = 0x80000000u / total_;
  std::uint32_t sum = 0;
  if (lookup_size_ == 0) {
    for (std::uint32_t k = 0; k < symbols_; ++k) {
      cumulative_[k] = (scale * sum) >> (31 - kSymbolShift);
      sum += counts_[k];
    }
  } else {
    std::uint32_t s = 0;
    for (std::uint32_t k = 0; k < symbols_; ++k) {
      cumulative_[k] = (scale * sum) >> (31 - kSymbolShift);
      sum += counts_[k];
      const std::uint32_t w = cumulative_[k] >> lookup_shift_;
      while (s < w) lookup_[++s] = k - 1;
    }
    lookup_[0] = 0;
    while (s <= lookup_size_) lookup_[++s] = symbols_ - 1;
  }
  cycle_ = (5 * cycle_) >> 2;
  const std::uint32_t max_cycle = (symbols_ + 6) << 3;
  if (cycle_ > max_cycle) cycle_ = max_cycle;
  countdown_ = cycle_;
}

ArithmeticDecoder::ArithmeticDecoder() = default;

ArithmeticDecoder::ArithmeticDecoder(const std::uint8_t* begin, const std::uint8_t* end, std::uint64_t file_offset,
                                     const std::string& path) {
  init(begin, end, file_offset, path);
}

void ArithmeticDecoder::init(const std::uint8_t* begin, const std::uint8_t* end, std::uint64_t file_offset,
                             const std::string& path, bool read_initial_bytes) {
  begin_ = pos_ = begin;
  end_ = end;
  file_offset_ = file_offset;
  path_ = path;
  length_ = kMaxLength;
  value_ = 0;
  if (read_initial_bytes)
    for (int i = 0; i < 4; ++i) value_ = (value_ << 8) | next_byte();
}

std::uint32_t ArithmeticDecoder::read_bits(std::uint32_t bits) {
  if (bits > 19) {  // the interval has only 24+ bits of precision: split off the low 16
    const std::uint32_t low = read_short();
    const std::uint32_t high = read_bits(bits - 16);
    return (high << 16) | low;
  }
  return read_raw(bits);
}

std::uint32_t ArithmeticDecoder::read_int() {
  const std::uint32_t low = read_short();
  const std::uint32_t high = read_short();
  return (high << 16) | low;
}

std::uint64_t ArithmeticDecoder::read_int64() {
  const std::uint64_t low = read_int();
  const std::uint64_t high = read_int();
  return (high << 32) | low;
}

void ArithmeticDecoder::overrun() const {
  const std::uint64_t n = static_cast<std::uint64_t>(end_ - begin_);
  throw Error(path_ + ": byte " + std::to_string(file_offset_ + n) +
              ": LAZ arithmetic decoder ran past the end of its " + std::to_string(n) +
              "-byte chunk/layer starting at byte " + std::to_string(file_offset_) + " (truncated or corrupt data)");
}

}  // namespace tinopt::laz
