// SPDX-License-Identifier: Apache-2.0
// Control allocation (E.3.3): rotor thrusts f from the collective thrust T and torque tau by
// inverting the morphology's allocation matrix (E.11–E.12 + drag torque), with per-rotor limits.
// Saturation policy (DESIGN §8): keep T and roll/pitch, sacrifice yaw; then shift T keeping
// roll/pitch; only then scale roll/pitch; finally clip. Allocation-free, no exceptions.
#pragma once
#include <Eigen/Core>

namespace swiftlet::control {

struct AllocationResult {
  Eigen::Vector4d f_N = Eigen::Vector4d::Zero();
  bool saturated = false;      // the requested wrench was not reproduced exactly
  double yaw_scale = 1.0;      // fraction of tau_z delivered
  double thrust_shift_N = 0.0; // change of collective thrust applied to fit roll/pitch
  double roll_pitch_scale = 1.0;
};

class ControlAllocation {
 public:
  // Stores the inverse of the 4x4 allocation matrix; false if it is (near) singular or the limits
  // are not ordered.
  bool set_model(const Eigen::Matrix4d& allocation, double f_min_N, double f_max_N);

  AllocationResult solve(double thrust_N, const Eigen::Vector3d& tau_B) const;

  const Eigen::Matrix4d& inverse() const { return inverse_; }

 private:
  // The interval [lo, hi] of s in [0, 1] with f0 + s d within limits; false if empty.
  bool scale_interval(const Eigen::Vector4d& f0, const Eigen::Vector4d& d, double& lo,
                      double& hi) const;
  // Shift t of smallest magnitude with f0 + t e within limits; false if there is none.
  bool min_shift(const Eigen::Vector4d& f0, double& t) const;

  Eigen::Matrix4d inverse_ = Eigen::Matrix4d::Zero();
  double f_min_N_ = 0.0;
  double f_max_N_ = 0.0;
};

}  // namespace swiftlet::control
