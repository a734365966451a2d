// SPDX-License-Identifier: Apache-2.0
// Perception-aware yaw for a camera facing the gap (thesis A.2.4): given the thrust axis z_b fixed
// by the trajectory, the optical axis closest to the gap direction d (A.7), its closed form (A.8),
// the remaining angle θ_min (A.9), and the yaw that realises it for a camera mounted with optical
// axis r3_B in the body frame (k = ⟨r3, z_b⟩ = r3_B.z()). Allocation-free, a few tens of ns.
#pragma once
#include <Eigen/Core>

namespace swiftlet::planning {

// A.8: argmax ⟨x, d⟩ s.t. ‖x‖ = 1, ⟨x, z_b⟩ = k. z_b unit, |k| ≤ 1. If d ∥ z_b every x on the
// circle is optimal; the function then returns the point along an arbitrary fixed direction ⟂ z_b.
Eigen::Vector3d optimal_optical_axis(const Eigen::Vector3d& d_W, const Eigen::Vector3d& z_b_W, double k);

// A.9: the angle between d and the optimal optical axis, rad. d ≠ 0.
double min_camera_angle(const Eigen::Vector3d& d_W, const Eigen::Vector3d& z_b_W, double k);

// Yaw ψ (flatness convention: x_C = (cos ψ, sin ψ, 0), y_B ∝ z_B × x_C, x_B = y_B × z_B) that puts
// the camera axis r3_B (body frame, unit) onto the A.8 optimum. Needs z_b.z() ≠ 0; if d ∥ z_b
// (no preferred yaw) returns fallback_yaw_rad.
double camera_yaw(const Eigen::Vector3d& d_W, const Eigen::Vector3d& z_b_W, const Eigen::Vector3d& r3_B,
                  double fallback_yaw_rad = 0.0);

// The body attitude R_WB of the flatness convention above, for tests and the controller's view.
Eigen::Matrix3d attitude_from_thrust_and_yaw(const Eigen::Vector3d& z_b_W, double yaw_rad);

}  // namespace swiftlet::planning
