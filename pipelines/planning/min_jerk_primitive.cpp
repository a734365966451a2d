// SPDX-License-Identifier: Apache-2.0
#include "pipelines/planning/min_jerk_primitive.hpp"

namespace swiftlet::planning {

MinJerkPrimitive::MinJerkPrimitive(const AxisState3& start, const AxisState3& end, double duration_s)
    : MinJerkPrimitive(start, EndState{end.p, end.v, end.a}, duration_s) {}

// Derivation (per axis, Pontryagin): minimise (1/T)∫ j² dt with state (p, v, a) and input j.
// The costates obey λ̇_p = 0, λ̇_v = −λ_p, λ̇_a = −λ_v and j* ∝ −λ_a, so j(t) = α t²/2 + β t + γ,
// λ_a ∝ j, λ_v ∝ −dj/dt = −(α t + β) and λ_p ∝ α. A free end derivative has a zero terminal
// costate: free a(T) ⇒ j(T) = 0, free v(T) ⇒ α T + β = 0. With the integrated end conditions
//   Δp = α T⁵/120 + β T⁴/24 + γ T³/6,  Δv = α T⁴/24 + β T³/6 + γ T²/2,  Δa = α T³/6 + β T²/2 + γ T
// (Δ as in DESIGN §8) each case is a 3×3 linear system; solved by hand:
//   all fixed:       DESIGN §8 matrix.
//   free a (j(T)=0): γ = −α T²/2 − β T ⇒ Δp = −(3/40)αT⁵ − (1/8)βT⁴, Δv = −(5/24)αT⁴ − (1/3)βT³
//                    ⇒ α = (320Δp − 120TΔv)/T⁵, β = (−200TΔp + 72T²Δv)/T⁵, γ = (40T²Δp − 12T³Δv)/T⁵.
//   free v (αT+β=0): Δp = −αT⁵/30 + γT³/6, Δa = −αT³/3 + γT
//                    ⇒ α = (90Δp − 15T²Δa)/(2T⁵), β = −αT, γ = (30T²Δp − 3T⁴Δa)/(2T⁵).
//   free v and a:    β = −αT, γ = αT²/2 ⇒ Δp = αT⁵/20 ⇒ α = 20Δp/T⁵, β = −20Δp/T⁴, γ = 10Δp/T³.
MinJerkPrimitive::MinJerkPrimitive(const AxisState3& start, const EndState& end, double duration_s)
    : s0_(start), T_(duration_s) {
  const double T = T_;
  const double T2 = T * T, T3 = T2 * T, T4 = T3 * T, T5 = T4 * T;
  const double inv_T5 = 1.0 / T5;
  const Eigen::Vector3d dp = end.p - start.p - start.v * T - 0.5 * start.a * T2;
  if (end.v && end.a) {
    const Eigen::Vector3d dv = *end.v - start.v - start.a * T;
    const Eigen::Vector3d da = *end.a - start.a;
    alpha_ = (720.0 * dp - 360.0 * T * dv + 60.0 * T2 * da) * inv_T5;
    beta_ = (-360.0 * T * dp + 168.0 * T2 * dv - 24.0 * T3 * da) * inv_T5;
    gamma_ = (60.0 * T2 * dp - 24.0 * T3 * dv + 3.0 * T4 * da) * inv_T5;
  } else if (end.v) {
    const Eigen::Vector3d dv = *end.v - start.v - start.a * T;
    alpha_ = (320.0 * dp - 120.0 * T * dv) * inv_T5;
    beta_ = (-200.0 * T * dp + 72.0 * T2 * dv) * inv_T5;
    gamma_ = (40.0 * T2 * dp - 12.0 * T3 * dv) * inv_T5;
  } else if (end.a) {
    const Eigen::Vector3d da = *end.a - start.a;
    alpha_ = (45.0 * dp - 7.5 * T2 * da) * inv_T5;
    beta_ = -T * alpha_;
    gamma_ = (15.0 * T2 * dp - 1.5 * T4 * da) * inv_T5;
  } else {
    alpha_ = 20.0 * dp * inv_T5;
    beta_ = -T * alpha_;
    gamma_ = 0.5 * T2 * alpha_;
  }
}

Eigen::Vector3d MinJerkPrimitive::position(double t) const {
  return alpha_ * (t * t * t * t * t / 120.0) + beta_ * (t * t * t * t / 24.0) + gamma_ * (t * t * t / 6.0) +
         s0_.a * (t * t / 2.0) + s0_.v * t + s0_.p;
}
Eigen::Vector3d MinJerkPrimitive::velocity(double t) const {
  return alpha_ * (t * t * t * t / 24.0) + beta_ * (t * t * t / 6.0) + gamma_ * (t * t / 2.0) + s0_.a * t + s0_.v;
}
Eigen::Vector3d MinJerkPrimitive::acceleration(double t) const {
  return alpha_ * (t * t * t / 6.0) + beta_ * (t * t / 2.0) + gamma_ * t + s0_.a;
}
Eigen::Vector3d MinJerkPrimitive::jerk(double t) const { return alpha_ * (t * t / 2.0) + beta_ * t + gamma_; }

double MinJerkPrimitive::jerk_cost() const {
  const double T = T_;
  const Eigen::Vector3d J = gamma_.cwiseAbs2() + beta_.cwiseProduct(gamma_) * T +
                            beta_.cwiseAbs2() * (T * T / 3.0) + alpha_.cwiseProduct(gamma_) * (T * T / 3.0) +
                            alpha_.cwiseProduct(beta_) * (T * T * T / 4.0) + alpha_.cwiseAbs2() * (T * T * T * T / 20.0);
  return J.sum();
}

Eigen::Matrix<double, 3, 6> MinJerkPrimitive::monomial_coeffs() const {
  Eigen::Matrix<double, 3, 6> c;
  c.col(0) = s0_.p;
  c.col(1) = s0_.v;
  c.col(2) = s0_.a / 2.0;
  c.col(3) = gamma_ / 6.0;
  c.col(4) = beta_ / 24.0;
  c.col(5) = alpha_ / 120.0;
  return c;
}

msg::ReferenceSegment to_segment(const MinJerkPrimitive& prim, int64_t t0_ns, double yaw0_rad, double yaw1_rad,
                                 bool armed) {
  msg::ReferenceSegment seg;
  seg.header.stamp_ns = t0_ns;
  seg.t0_ns = t0_ns;
  seg.duration_s = prim.duration_s();
  seg.coeffs = prim.monomial_coeffs();
  seg.yaw0_rad = yaw0_rad;
  seg.yaw1_rad = yaw1_rad;
  seg.armed = armed;
  return seg;
}

}  // namespace swiftlet::planning
