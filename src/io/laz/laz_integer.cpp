// The k-bit-class integer corrector of LAZ.
#include "io/laz/laz_integer.h"

#include <limits>

#include "core/error.h"

namespace tinopt::laz {

IntegerDecompressor::IntegerDecompressor(std::uint32_t bits, std::uint32_t contexts, std::uint32_t bits_high,
                                         std::uint32_t range)
    : bits_high_(bits_high) {
  if (contexts == 0) throw Error("LAZ integer decompressor with no contexts");
  if (bits_high == 0 || bits_high > 11) throw Error("LAZ integer decompressor: bits_high must be 1-11");
  if (range != 0) {
    // Smallest power of two holding `range` values.
    corr_range_ = range;
    corr_bits_ = 0;
    for (std::uint32_t r = range; r != 0; r >>= 1) ++corr_bits_;
    if (corr_range_ == (1u << (corr_bits_ - 1))) --corr_bits_;
    corr_min_ = -static_cast<std::int32_t>(corr_range_ / 2);
  } else if (bits != 0 && bits < 32) {
    corr_bits_ = bits;
    corr_range_ = 1u << bits;
    corr_min_ = -static_cast<std::int32_t>(corr_range_ / 2);
  } else {
    corr_bits_ = 32;
    corr_range_ = 0;
    corr_min_ = std::numeric_limits<std::int32_t>::min();
  }
  k_models_.assign(contexts, SymbolModel(corr_bits_ + 1));
  correctors_.reserve(corr_bits_);
  for (std::uint32_t i = 1; i <= corr_bits_; ++i) correctors_.emplace_back(1u << (i <= bits_high_ ? i : bits_high_));
  corrector_epoch_.assign(corr_bits_, epoch_);  // freshly constructed models are already reset
}

void IntegerDecompressor::init() {
  for (SymbolModel& m : k_models_) m.reset();
  zero_one_.reset();
  if (++epoch_ == 0) {  // wrapped after 2^32 chunks: reset eagerly once so no stale epoch can match
    for (SymbolModel& m : correctors_) m.reset();
    epoch_ = 1;
    corrector_epoch_.assign(corr_bits_, epoch_);
  }
  k_ = 0;
}

std::int32_t IntegerDecompressor::decompress(ArithmeticDecoder& dec, std::int32_t predicted, std::uint32_t context) {
  std::uint32_t real = static_cast<std::uint32_t>(predicted) + static_cast<std::uint32_t>(read_corrector(dec, k_models_[context]));
  // Fold back into [0, range): the corrector was taken modulo the range.
  if (static_cast<std::int32_t>(real) < 0)
    real += corr_range_;
  else if (real >= corr_range_)
    real -= corr_range_;
  return static_cast<std::int32_t>(real);
}

std::int32_t IntegerDecompressor::read_corrector(ArithmeticDecoder& dec, SymbolModel& k_model) {
  k_ = dec.decode_symbol(k_model);
  if (k_ == 0) return static_cast<std::int32_t>(dec.decode_bit(zero_one_));
  if (k_ >= 32) return corr_min_;
  SymbolModel& corrector = correctors_[k_ - 1];
  if (corrector_epoch_[k_ - 1] != epoch_) {
    corrector.reset();
    corrector_epoch_[k_ - 1] = epoch_;
  }
  std::uint32_t c;
  if (k_ <= bits_high_) {
    c = dec.decode_symbol(corrector);
  } else {
    const std::uint32_t low_bits = k_ - bits_high_;
    c = dec.decode_symbol(corrector);
    c = (c << low_bits) | dec.read_bits(low_bits);
  }
  // c in [0, 2^k) maps to the corrections -(2^k - 1)..-2^(k-1) and 2^(k-1)..2^k.
  if (c >= (1u << (k_ - 1)))
    c += 1;
  else
    c -= (1u << k_) - 1;
  return static_cast<std::int32_t>(c);
}

}  // namespace tinopt::laz
