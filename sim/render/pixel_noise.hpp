// SPDX-License-Identifier: Apache-2.0
// Exposure noise that is a pure function of (seed, frame index, pixel): a counter-based
// generator (a 64-bit avalanche mix of the counter) instead of a sequential RNG, so the rows can
// be rendered by any thread in any order and the image stays bit-identical.
#pragma once
#include <array>
#include <cmath>
#include <cstdint>

namespace swiftlet::sim {

// Bijective 64-bit mix with full avalanche (the splitmix64 output function).
inline uint64_t mix64(uint64_t z) {
  z ^= z >> 30;
  z *= 0xbf58476d1ce4e5b9ull;
  z ^= z >> 27;
  z *= 0x94d049bb133111ebull;
  z ^= z >> 31;
  return z;
}

class PixelNoise {
 public:
  static constexpr int kBits = 12;

  PixelNoise() {
    // Standard normal quantiles at the mid-points of 2^kBits equal-probability bins, by
    // bisection on Phi(x) = erfc(-x / sqrt 2) / 2 (start-up only).
    for (int i = 0; i < kTable; ++i) {
      const double p = (i + 0.5) / kTable;
      double lo = -10.0, hi = 10.0;
      for (int it = 0; it < 80; ++it) {
        const double mid = 0.5 * (lo + hi);
        (0.5 * std::erfc(-mid / std::sqrt(2.0)) < p ? lo : hi) = mid;
      }
      quantile_[static_cast<size_t>(i)] = static_cast<float>(0.5 * (lo + hi));
    }
  }

  // The key of one frame; pixel values then come from gaussian(frame_key, pixel).
  static uint64_t frame_key(uint64_t seed, uint64_t frame_index) {
    return mix64(mix64(seed ^ 0x5eed5eed5eed5eedull) + frame_index * 0x9e3779b97f4a7c15ull);
  }
  // Four standard normal samples (truncated at +-3.5 sigma by the table resolution) for a group of
  // four pixels: each takes the top kBits of its 16-bit quarter of one hash of the group's counter.
  void gaussian4(uint64_t frame_key, uint64_t group, float out[4]) const {
    const uint64_t h = mix64(frame_key + group * 0xd1b54a32d192ed03ull);
    for (int i = 0; i < 4; ++i) out[i] = quantile_[static_cast<size_t>((h >> (16 * i + 16 - kBits)) & (kTable - 1))];
  }

 private:
  static constexpr int kTable = 1 << kBits;
  std::array<float, kTable> quantile_{};
};

}  // namespace swiftlet::sim
