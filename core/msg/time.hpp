// SPDX-License-Identifier: Apache-2.0
// Time is int64 nanoseconds everywhere (DESIGN §7); seconds as double only at the maths boundary.
#pragma once
#include <cstdint>

namespace swiftlet {

inline constexpr int64_t kNsPerUs = 1'000;
inline constexpr int64_t kNsPerMs = 1'000'000;
inline constexpr int64_t kNsPerS = 1'000'000'000;

constexpr double ns_to_s(int64_t ns) { return static_cast<double>(ns) * 1e-9; }
constexpr double ns_to_us(int64_t ns) { return static_cast<double>(ns) * 1e-3; }
constexpr int64_t s_to_ns(double s) { return static_cast<int64_t>(s * 1e9 + (s >= 0 ? 0.5 : -0.5)); }

}  // namespace swiftlet
