// adrc/sim/random.hpp — a small, fully specified random-number generator, so that a seed gives
// the same numbers with every compiler and standard library (std::normal_distribution does not:
// its algorithm is implementation-defined).
//
//   SplitMix64        Steele, Lea & Flood (2014): a 64-bit mixer; used to derive independent
//                     stream seeds, seed_for(seed, i) = splitmix64 of (seed, i).
//   Xoshiro256ss      Blackman & Vigna (2018) xoshiro256**, period 2^256 − 1, state seeded by
//                     SplitMix64 as its authors recommend.
//   uniform()         53-bit uniform in [0, 1): (next() >> 11)·2^−53.
//   normal()          standard normal by the Box–Muller transform, both values used.
#pragma once

#include <cmath>
#include <cstdint>

namespace adrc::sim {

inline std::uint64_t splitmix64(std::uint64_t& state) {
  std::uint64_t z = (state += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

/// The seed of stream i derived from a master seed: distinct, well-mixed seeds for i = 0, 1, …
inline std::uint64_t seed_for(std::uint64_t seed, std::uint64_t i) {
  std::uint64_t s = seed;
  const std::uint64_t a = splitmix64(s);
  std::uint64_t t = a ^ (i * 0xd1b54a32d192ed03ULL);
  return splitmix64(t);
}

class Xoshiro256ss {
 public:
  explicit Xoshiro256ss(std::uint64_t seed = 0) {
    for (auto& w : s_) w = splitmix64(seed);
  }

  std::uint64_t next() {
    const std::uint64_t result = rotl(s_[1] * 5, 7) * 9;
    const std::uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = rotl(s_[3], 45);
    return result;
  }

  /// Uniform in [0, 1).
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }

  /// Uniform in [a, b).
  double uniform(double a, double b) { return a + (b - a) * uniform(); }

  /// Standard normal N(0, 1).
  double normal() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    double u1 = uniform();
    while (u1 <= 0.0) u1 = uniform();  // log(0) excluded; probability 2^-53
    const double u2 = uniform();
    const double r = std::sqrt(-2.0 * std::log(u1));
    const double a = 6.283185307179586476925 * u2;
    spare_ = r * std::sin(a);
    has_spare_ = true;
    return r * std::cos(a);
  }

 private:
  static std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  std::uint64_t s_[4];
  double spare_ = 0.0;
  bool has_spare_ = false;
};

}  // namespace adrc::sim
