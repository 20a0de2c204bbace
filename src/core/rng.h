// A small, fast, seedable generator (xoshiro256**, seeded by splitmix64): the same stream on every
// platform, so a --seed reproduces a run to the byte (std distributions are implementation-defined).
#pragma once
#include <bit>
#include <cstdint>

namespace tinopt {

struct Rng {
  std::uint64_t s[4];  // public: tests check the seeding against published splitmix64 values

  explicit Rng(std::uint64_t seed) {
    for (auto& w : s) w = splitmix64(seed);  // nearby seeds give unrelated, never all-zero, states
  }
  std::uint64_t next() {
    const std::uint64_t result = std::rotl(s[1] * 5, 7) * 9;
    const std::uint64_t t = s[1] << 17;
    s[2] ^= s[0];
    s[3] ^= s[1];
    s[1] ^= s[2];
    s[0] ^= s[3];
    s[2] ^= t;
    s[3] = std::rotl(s[3], 45);
    return result;
  }
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }  // [0, 1), top 53 bits
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  // Uniform in [0, n): Lemire's multiply-shift (bias below 2^-32 for the sizes used here).
  std::uint32_t below(std::uint32_t n) {
    return static_cast<std::uint32_t>(((next() >> 32) * static_cast<std::uint64_t>(n)) >> 32);
  }

  static std::uint64_t splitmix64(std::uint64_t& x) {
    std::uint64_t z = (x += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
  }
};

}  // namespace tinopt
