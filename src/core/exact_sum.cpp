#include "core/exact_sum.h"

#include <bit>
#include <cmath>
#include <cstdint>

namespace tinopt {

void ExactSum::add(double x) {
  const auto bits = std::bit_cast<std::uint64_t>(x);
  const int e = static_cast<int>((bits >> 52) & 0x7ff);
  if (e == 0x7ff) {
    special_ += x;
    return;
  }
  const std::uint64_t m = (bits & ((std::uint64_t{1} << 52) - 1)) | (e != 0 ? std::uint64_t{1} << 52 : 0);
  const int scale = e != 0 ? e : 1;
  const __int128 v = static_cast<__int128>(m) << (scale & 31);
  chunk_[scale >> 5] += (bits >> 63) != 0 ? -v : v;
}

void ExactSum::add(const ExactSum& other) {
  for (int c = 0; c < kChunks; ++c) chunk_[c] += other.chunk_[c];
  special_ += other.special_;
}

double ExactSum::value() const {
  if (special_ != 0 || std::isnan(special_)) return special_;
  // Carry into 32-bit limbs: limb c weighs 2^(32 c - 1075), and a chunk's 128 bits reach three limbs above
  // it. A negative sum leaves a negative carry out of the top; then the negated chunks give its magnitude.
  constexpr int kLimbs = kChunks + 3;
  auto limbs = [&](bool negate, std::array<std::uint32_t, kLimbs>& limb) {
    __int128 carry = 0;
    for (int c = 0; c < kLimbs; ++c) {
      const __int128 v = (c < kChunks ? (negate ? -chunk_[c] : chunk_[c]) : 0) + carry;
      carry = v >> 32;  // arithmetic: v - carry * 2^32 lies in [0, 2^32)
      limb[c] = static_cast<std::uint32_t>(v - carry * (__int128{1} << 32));
    }
    return carry;
  };
  std::array<std::uint32_t, kLimbs> limb{};
  const bool negative = limbs(false, limb) < 0;
  if (negative) limbs(true, limb);
  int hi = kLimbs - 1;
  while (hi >= 0 && limb[hi] == 0) --hi;
  if (hi < 0) return 0.0;
  // The top three limbs (96 bits) hold the 53 significant bits and the rounding bit; whatever lies below
  // them, or below the 64 bits kept, only decides ties, as a sticky bit in bit 0.
  unsigned __int128 w = 0;
  for (int c = hi; c >= hi - 2; --c) w = (w << 32) | (c >= 0 ? limb[c] : 0u);
  bool sticky = false;
  for (int c = hi - 3; c >= 0; --c) sticky = sticky || limb[c] != 0;
  const int shift = static_cast<int>(std::countl_zero(static_cast<std::uint64_t>(w >> 64)));  // top limb is nonzero
  w <<= shift;
  std::uint64_t top64 = static_cast<std::uint64_t>(w >> 64);
  sticky = sticky || static_cast<std::uint64_t>(w) != 0;
  top64 |= sticky ? 1 : 0;
  // value = top64 * 2^(64 - shift + 32 (hi - 2) - 1075); the conversion of top64 rounds once, correctly.
  const double r = std::ldexp(static_cast<double>(top64), 64 - shift + 32 * (hi - 2) - 1075);
  return negative ? -r : r;
}

}  // namespace tinopt
