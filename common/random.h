#pragma once

// Deterministic random numbers that are the same with every standard library: splitmix64 for
// deriving seeds, and a standard normal by Box-Muller from our own uniforms (no
// std::*_distribution, whose output differs between implementations).

#include <cmath>
#include <cstdint>
#include <random>

#include "common/math_constants.h"

namespace warmstart {

inline constexpr uint64_t kSplitMix64Increment = 0x9E3779B97F4A7C15ull;  // 2^64 / golden ratio

// splitmix64's output function: mixes the bits of z (well enough that neighbouring inputs give
// unrelated outputs).
inline uint64_t SplitMix64Finalize(uint64_t z) {
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

// One step of splitmix64 from state x.
inline uint64_t SplitMix64(uint64_t x) { return SplitMix64Finalize(x + kSplitMix64Increment); }

inline double StandardNormal(std::mt19937_64& rng) {
  auto unit = [&rng] {  // (0, 1)
    return (static_cast<double>(rng() >> 11) + 0.5) * (1.0 / 9007199254740992.0);
  };
  const double u = unit();
  const double v = unit();
  return std::sqrt(-2.0 * std::log(u)) * std::cos(2.0 * kPi * v);
}

}  // namespace warmstart
