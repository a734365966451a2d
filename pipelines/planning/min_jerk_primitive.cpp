// SPDX-License-Identifier: Apache-2.0
#include "pipelines/planning/min_jerk_primitive.hpp"

namespace swiftlet::planning {

MinJerkPrimitive::MinJerkPrimitive(const AxisState3& start, const AxisState3& end, double duration_s)
    : s0_(start), T_(duration_s) {
  const double T = T_;
  const double T2 = T * T, T3 = T2 * T, T4 = T3 * T, T5 = T4 * T;
  const Eigen::Vector3d dp = end.p - start.p - start.v * T - 0.5 * start.a * T2;
  const Eigen::Vector3d dv = end.v - start.v - start.a * T;
  const Eigen::Vector3d da = end.a - start.a;
  alpha_ = (720.0 * dp - 360.0 * T * dv + 60.0 * T2 * da) / T5;
  beta_ = (-360.0 * T * dp + 168.0 * T2 * dv - 24.0 * T3 * da) / T5;
  gamma_ = (60.0 * T2 * dp - 24.0 * T3 * dv + 3.0 * T4 * da) / T5;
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
