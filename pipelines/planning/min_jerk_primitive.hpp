// SPDX-License-Identifier: Apache-2.0
// Minimum-jerk motion primitive (Mueller, Hehn, D'Andrea 2015; DESIGN §8; thesis A.2.3, F.2.4).
// In: start (p0, v0, a0), end position with optional end velocity/acceleration, duration T.
// Out, per axis: p(t) = α t⁵/120 + β t⁴/24 + γ t³/6 + a0 t²/2 + v0 t + p0, the mean squared
// jerk J of DESIGN §8 and a ReferenceSegment. Free end derivatives have zero terminal costates.
#pragma once
#include <optional>

#include <Eigen/Core>

#include "core/msg/reference.hpp"

namespace swiftlet::planning {

struct AxisState3 {
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  Eigen::Vector3d v = Eigen::Vector3d::Zero();
  Eigen::Vector3d a = Eigen::Vector3d::Zero();
};

// End state with the position fixed; an empty v or a leaves that derivative free (all axes).
struct EndState {
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  std::optional<Eigen::Vector3d> v;
  std::optional<Eigen::Vector3d> a;
};

class MinJerkPrimitive {
 public:
  // Fully fixed end state. duration_s must be > 0.
  MinJerkPrimitive(const AxisState3& start, const AxisState3& end, double duration_s);
  // End position fixed, end velocity and/or acceleration optionally free. duration_s must be > 0.
  MinJerkPrimitive(const AxisState3& start, const EndState& end, double duration_s);

  double duration_s() const { return T_; }
  Eigen::Vector3d position(double t) const;
  Eigen::Vector3d velocity(double t) const;
  Eigen::Vector3d acceleration(double t) const;
  Eigen::Vector3d jerk(double t) const;
  // d jerk / dt (constant-jerk-rate term of the optimum): α t + β.
  Eigen::Vector3d snap(double t) const { return alpha_ * t + beta_; }
  // Σ over axes of the mean squared jerk (the J of DESIGN §8).
  double jerk_cost() const;
  // Monomial coefficients c_k of p(t) = Σ c_k t^k, k = 0..5, as ReferenceSegment wants them.
  Eigen::Matrix<double, 3, 6> monomial_coeffs() const;

  const AxisState3& start() const { return s0_; }
  const Eigen::Vector3d& alpha() const { return alpha_; }
  const Eigen::Vector3d& beta() const { return beta_; }
  const Eigen::Vector3d& gamma() const { return gamma_; }

 private:
  AxisState3 s0_;
  double T_;
  Eigen::Vector3d alpha_, beta_, gamma_;
};

// A ReferenceSegment that follows `prim` from t0_ns with yaw moving from yaw0 to yaw1.
msg::ReferenceSegment to_segment(const MinJerkPrimitive& prim, int64_t t0_ns, double yaw0_rad, double yaw1_rad,
                                 bool armed);

}  // namespace swiftlet::planning
