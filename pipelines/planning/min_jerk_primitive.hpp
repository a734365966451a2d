// SPDX-License-Identifier: Apache-2.0
// Minimum-jerk motion primitive with fixed start and end states (Mueller, Hehn, D'Andrea 2015;
// DESIGN §8), per axis: p(t) = α t⁵/120 + β t⁴/24 + γ t³/6 + a0 t²/2 + v0 t + p0.
// Free end states and the recursive input-feasibility test come with the gap planner (A.2).
#pragma once
#include <Eigen/Core>

#include "core/msg/reference.hpp"

namespace swiftlet::planning {

struct AxisState3 {
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  Eigen::Vector3d v = Eigen::Vector3d::Zero();
  Eigen::Vector3d a = Eigen::Vector3d::Zero();
};

class MinJerkPrimitive {
 public:
  // duration_s must be > 0.
  MinJerkPrimitive(const AxisState3& start, const AxisState3& end, double duration_s);

  double duration_s() const { return T_; }
  Eigen::Vector3d position(double t) const;
  Eigen::Vector3d velocity(double t) const;
  Eigen::Vector3d acceleration(double t) const;
  Eigen::Vector3d jerk(double t) const;
  // Σ over axes of the mean squared jerk (the J of DESIGN §8).
  double jerk_cost() const;
  // Monomial coefficients c_k of p(t) = Σ c_k t^k, k = 0..5, as ReferenceSegment wants them.
  Eigen::Matrix<double, 3, 6> monomial_coeffs() const;

 private:
  AxisState3 s0_;
  double T_;
  Eigen::Vector3d alpha_, beta_, gamma_;
};

// A ReferenceSegment that follows `prim` from t0_ns with yaw moving from yaw0 to yaw1.
msg::ReferenceSegment to_segment(const MinJerkPrimitive& prim, int64_t t0_ns, double yaw0_rad, double yaw1_rad,
                                 bool armed);

}  // namespace swiftlet::planning
