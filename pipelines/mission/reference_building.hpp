// SPDX-License-Identifier: Apache-2.0
// Small builders the mission state machines share: the yaw of an attitude, a hold-position
// segment, a rest-to-rest min-jerk segment (DESIGN §8) with yaw taking the short way round, and
// a quintic segment fitted to any smooth reference over a preview window (for the PAMPC missions,
// whose MPC samples one segment over its whole 2 s horizon, B.5.1), with the C2 speed profile
// those missions fly their paths with.
#pragma once
#include <algorithm>
#include <cmath>
#include <numbers>

#include <Eigen/Geometry>
#include <Eigen/QR>

#include "core/msg/reference.hpp"
#include "pipelines/planning/min_jerk_primitive.hpp"

namespace swiftlet::mission {

inline double yaw_of(const Eigen::Quaterniond& q) {
  return std::atan2(2.0 * (q.w() * q.z() + q.x() * q.y()), 1.0 - 2.0 * (q.y() * q.y() + q.z() * q.z()));
}

// `to` shifted by whole turns to lie within π of `from`, so interpolation takes the short way.
inline double unwrap_near(double from, double to) { return from + std::remainder(to - from, 2.0 * std::numbers::pi); }

inline msg::ReferenceSegment hold_segment(const Eigen::Vector3d& p, double yaw, int64_t t_ns, bool armed) {
  msg::ReferenceSegment seg;
  seg.header.stamp_ns = t_ns;
  seg.t0_ns = t_ns;
  seg.coeffs.col(0) = p;
  seg.yaw0_rad = seg.yaw1_rad = yaw;
  seg.armed = armed;
  return seg;
}

inline msg::ReferenceSegment min_jerk_segment(const planning::AxisState3& from, const planning::AxisState3& to,
                                              double T, double yaw0, double yaw1, int64_t t_ns) {
  return planning::to_segment(planning::MinJerkPrimitive(from, to, T), t_ns, yaw0, unwrap_near(yaw0, yaw1), true);
}

inline msg::ReferenceSegment min_jerk_segment(const Eigen::Vector3d& from, const Eigen::Vector3d& to, double T,
                                              double yaw, int64_t t_ns) {
  planning::AxisState3 a, b;
  a.p = from;
  b.p = to;
  return min_jerk_segment(a, b, T, yaw, yaw, t_ns);
}

// Least-squares quintic through p_at(τ) on kNodes Chebyshev nodes of [0, window_s], τ in seconds
// after t0_ns: the ReferenceSegment (one polynomial per axis) closest to a smooth reference over
// the window. Chebyshev nodes keep the error spread evenly instead of growing at the window's
// ends, where the controller (τ = 0) and the horizon's end read it. Fitted in s = τ/T ∈ [0, 1]
// so the 6-column Vandermonde stays well conditioned, then c_k = b_k / T^k. Fixed-size Eigen
// throughout: no allocation, fine for the 50 Hz mission step. Yaw and flags are the caller's.
template <int kNodes = 16, class F>
msg::ReferenceSegment fit_quintic_segment(const F& p_at, int64_t t0_ns, double window_s) {
  static_assert(kNodes >= 6, "a quintic needs at least 6 nodes");
  Eigen::Matrix<double, kNodes, 6> V;
  Eigen::Matrix<double, kNodes, 3> Y;
  for (int i = 0; i < kNodes; ++i) {
    const double s = 0.5 * (1.0 - std::cos((2.0 * i + 1.0) * std::numbers::pi / (2.0 * kNodes)));
    double sk = 1.0;
    for (int k = 0; k < 6; ++k, sk *= s) V(i, k) = sk;
    Y.row(i) = p_at(s * window_s).transpose();
  }
  const Eigen::Matrix<double, 6, 3> b = Eigen::HouseholderQR<Eigen::Matrix<double, kNodes, 6>>(V).solve(Y);
  msg::ReferenceSegment seg;
  seg.header.stamp_ns = t0_ns;
  seg.t0_ns = t0_ns;
  seg.duration_s = window_s;
  double Tk = 1.0;
  for (int k = 0; k < 6; ++k, Tk *= window_s) seg.coeffs.col(k) = b.row(k).transpose() / Tk;
  seg.armed = true;
  return seg;
}

// Distance along a path flown from rest to rest: speed rises from 0 to v over ramp_s with the
// quintic smoothstep S(u) = 10u³ − 15u⁴ + 6u⁵ (so acceleration and jerk are continuous and zero
// at the ramp's ends), holds v, and falls back to 0 over the last ramp_s, covering length_m in
// all. Each ramp covers v·ramp_s/2 (∫S = 1/2). Requires length_m ≥ v·ramp_s.
struct RestToRestProfile {
  double v = 1.0;
  double ramp_s = 1.0;
  double length_m = 1.0;

  double duration_s() const { return length_m / v + ramp_s; }
  // Arc length at time t (s since the start), clamped to [0, length_m].
  double arc_m(double t) const {
    const double T = duration_s();
    if (t <= 0.0) return 0.0;
    if (t >= T) return length_m;
    const auto ramp = [this](double tau) {  // distance after tau of a ramp-up
      const double u = std::clamp(tau / ramp_s, 0.0, 1.0);
      const double u4 = u * u * u * u;
      return v * ramp_s * (2.5 * u4 - 3.0 * u4 * u + u4 * u * u);
    };
    if (t < ramp_s) return ramp(t);
    if (t <= T - ramp_s) return 0.5 * v * ramp_s + v * (t - ramp_s);
    return length_m - ramp(T - t);
  }
};

}  // namespace swiftlet::mission
