// SPDX-License-Identifier: BSD-3-Clause
// Counter-based random numbers: every value is a hash of (seed, stream, index), so a render gives
// the same bytes whatever the thread count or the order in which pixels and frames are made.
#pragma once

#include <cmath>
#include <cstdint>

namespace vkvio::sim {

/// SplitMix64's finaliser: a bijective 64-bit mix with good avalanche.
constexpr uint64_t mix64(uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

constexpr uint64_t hash_combine(uint64_t a, uint64_t b) { return mix64(a ^ mix64(b)); }

/// Uniform in [0, 1) from the top 53 bits.
inline double to_unit(uint64_t bits) { return static_cast<double>(bits >> 11) * 0x1.0p-53; }

/// A sequential stream (for the IMU noise and bias walks, which are inherently sequential).
class RandomStream {
 public:
  RandomStream(uint64_t seed, uint64_t stream) : state_(hash_combine(seed, stream)) {}
  uint64_t next_bits() { return mix64(state_ += 0x9E3779B97F4A7C15ull); }
  double uniform() { return to_unit(next_bits()); }
  /// Standard normal by Box-Muller (exact, used where few values are drawn: the IMU).
  double normal() {
    const double u1 = 1.0 - uniform();  // (0, 1]: log() stays finite
    const double u2 = uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
  }

 private:
  uint64_t state_;
};

/// Approximately normal (σ = 1) from one 64-bit hash: the sum of four 16-bit uniforms (Irwin-Hall,
/// bounded at ±3.46). Cheap enough for per-pixel image noise, where the tails do not matter.
inline float fast_normal(uint64_t bits) {
  const float sum = static_cast<float>(bits & 0xFFFF) + static_cast<float>((bits >> 16) & 0xFFFF) +
                    static_cast<float>((bits >> 32) & 0xFFFF) + static_cast<float>(bits >> 48);
  // mean 2·65535, variance 4·65536²/12 → σ = 65536/√3
  return (sum - 131070.0f) * (1.7320508f / 65536.0f);
}

}  // namespace vkvio::sim
