// SPDX-License-Identifier: Apache-2.0
// Sampling a ReferenceSegment at a time: p and its derivatives from the polynomial, yaw linear.
// Plain maths on a message, shared by the controller task and the sim's scorer.
#pragma once
#include <algorithm>

#include "core/msg/reference.hpp"
#include "core/msg/time.hpp"

namespace swiftlet::msg {

inline ReferenceState sample(const ReferenceSegment& seg, int64_t t_ns) {
  const double T = seg.duration_s;
  const double t_raw = ns_to_s(t_ns - seg.t0_ns);
  const bool past_end = t_raw > T;
  const double t = std::clamp(t_raw, 0.0, T);
  ReferenceState r;
  r.header = seg.header;
  r.header.stamp_ns = t_ns;
  for (int k = 5; k >= 0; --k) {  // Horner for p, v, a, j
    r.p_W = r.p_W * t + seg.coeffs.col(k);
    if (k >= 1) r.v_W = r.v_W * t + static_cast<double>(k) * seg.coeffs.col(k);
    if (k >= 2) r.a_W = r.a_W * t + static_cast<double>(k * (k - 1)) * seg.coeffs.col(k);
    if (k >= 3) r.j_W = r.j_W * t + static_cast<double>(k * (k - 1) * (k - 2)) * seg.coeffs.col(k);
  }
  if (past_end) {  // hold the end point: derivatives beyond the segment are not commanded
    r.v_W.setZero();
    r.a_W.setZero();
    r.j_W.setZero();
  }
  const double frac = T > 0 ? t / T : 1.0;
  r.yaw_rad = seg.yaw0_rad + frac * (seg.yaw1_rad - seg.yaw0_rad);
  r.yaw_rate_radps = (T > 0 && !past_end) ? (seg.yaw1_rad - seg.yaw0_rad) / T : 0.0;
  return r;
}

}  // namespace swiftlet::msg
