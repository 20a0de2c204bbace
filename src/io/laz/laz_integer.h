// LAZ integer correction: an integer is sent as the difference to a prediction, coded as the number k of
// significant bits of the difference (one adaptive symbol per context) followed by the k-bit corrector,
// whose top `bits_high` bits go through an adaptive model per k and whose remaining low bits are raw.
#pragma once
#include <cstdint>
#include <vector>

#include "io/laz/laz_arithmetic.h"

namespace tinopt::laz {

class IntegerDecompressor {
 public:
  // `bits`: width of the values (they wrap modulo 2^bits); `range` (if non-zero) overrides it with an
  // arbitrary modulus; `contexts`: number of independent k models selected by the caller.
  explicit IntegerDecompressor(std::uint32_t bits = 16, std::uint32_t contexts = 1, std::uint32_t bits_high = 8,
                               std::uint32_t range = 0);
  void init();  // resets every model (start of a chunk)
  std::int32_t decompress(ArithmeticDecoder& dec, std::int32_t predicted, std::uint32_t context = 0);
  std::uint32_t k() const { return k_; }  // k of the last call; some items derive contexts from it

 private:
  std::int32_t read_corrector(ArithmeticDecoder& dec, SymbolModel& k_model);

  std::uint32_t bits_high_ = 8;
  std::uint32_t corr_bits_ = 0;
  std::uint32_t corr_range_ = 0;  // 0 means the full 2^32
  std::int32_t corr_min_ = 0;
  std::uint32_t k_ = 0;
  std::vector<SymbolModel> k_models_;    // one per context, corr_bits_ + 1 symbols
  BitModel zero_one_;                    // k == 0: the corrector is 0 or 1
  std::vector<SymbolModel> correctors_;  // correctors_[k - 1] for k = 1..corr_bits_
  // Resetting all 32 correctors costs more than decoding a small chunk, and most are never used: each is
  // reset on its first use after init(), when its epoch differs from the current one.
  std::vector<std::uint32_t> corrector_epoch_;
  std::uint32_t epoch_ = 1;
};

}  // namespace tinopt::laz
