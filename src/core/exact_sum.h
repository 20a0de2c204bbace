// A sum of doubles that does not depend on the order of its terms: every term is added exactly into a
// fixed-point accumulator, and only the result is rounded (to nearest, ties to even). So a TIN's energy
// has the same bits whatever its triangle order, its numbering or the number of threads that summed it.
#pragma once
#include <array>

namespace tinopt {

class ExactSum {
 public:
  // Adds x exactly: a few integer operations, no rounding. Infinities and NaN are summed aside and win.
  void add(double x);
  // Adds every term of `other`, as if they had been added here.
  void add(const ExactSum& other);
  // The exact sum rounded to the nearest double (in the subnormal range the last bit may be rounded twice).
  double value() const;

 private:
  // A finite double is m * 2^(e - 1075), m < 2^53, e its biased exponent (1 for subnormals). Chunk e / 32
  // gathers m * 2^(e % 32) (below 2^85), so 2^42 terms fit before its 128 bits could overflow.
  static constexpr int kChunks = 64;
  std::array<__int128, kChunks> chunk_{};
  double special_ = 0;  // the infinities and NaNs, summed as doubles
};

}  // namespace tinopt
