// SPDX-License-Identifier: Apache-2.0
// Four-lane float/int vectors (GCC vector extensions: SSE2 on x86-64, NEON on ARM) for the
// renderer's per-row loops; the compiler does not if-convert the nearest-hit selects by itself.
// Loads and stores go through memcpy, so any float array works (no alignment or aliasing rules).
#pragma once
#include <bit>
#include <cstdint>
#include <cstring>

namespace swiftlet::sim::simd4 {

using f4 = float __attribute__((vector_size(16)));
using i4 = int32_t __attribute__((vector_size(16)));  // lane masks: -1 true, 0 false

inline f4 load(const float* p) {
  f4 v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
inline i4 load(const int32_t* p) {
  i4 v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
inline void store(float* p, f4 v) { std::memcpy(p, &v, sizeof v); }
inline void store(int32_t* p, i4 v) { std::memcpy(p, &v, sizeof v); }
inline f4 splat(float x) { return f4{x, x, x, x}; }
inline i4 splat(int32_t x) { return i4{x, x, x, x}; }
inline f4 min(f4 a, f4 b) { return a < b ? a : b; }
inline f4 max(f4 a, f4 b) { return a > b ? a : b; }
inline f4 abs(f4 a) { return std::bit_cast<f4>(std::bit_cast<i4>(a) & 0x7fffffff); }

}  // namespace swiftlet::sim::simd4
