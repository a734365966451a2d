// SPDX-License-Identifier: Apache-2.0
#include "pipelines/control/position_controller.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

#include "core/msg/gravity.hpp"

namespace swiftlet::control {

msg::RateThrustCommand position_control(const msg::StateEstimate& x,
                                        const msg::ReferenceState& ref,
                                        const PositionControllerParams& p) {
  msg::RateThrustCommand cmd;
  cmd.header = x.header;
  cmd.armed = true;

  // a_des = a_ref + K_p (p_ref - p) + K_v (v_ref - v) - g, g = (0, 0, -9.81).
  Eigen::Vector3d a_des = ref.a_W + p.k_p.cwiseProduct(ref.p_W - x.p_WB) +
                          p.k_v.cwiseProduct(ref.v_W - x.v_WB) +
                          Eigen::Vector3d(0.0, 0.0, kGravity_mps2);
  const Eigen::Matrix3d R_WB = x.q_WB.normalized().toRotationMatrix();
  if (p.drag_feedforward) a_des += R_WB * p.drag_per_mass_B.cwiseProduct(R_WB.transpose() * ref.v_W);
  // Tilt limit: keep the vertical demand (never below c_min: the thrust must point up), shrink
  // the horizontal one; altitude is what keeps the vehicle out of the ground.
  a_des.z() = std::max(a_des.z(), p.c_min_mps2);
  const double a_xy = a_des.head<2>().norm();
  const double a_xy_max = a_des.z() * std::tan(p.max_tilt_rad);
  if (a_xy > a_xy_max) a_des.head<2>() *= a_xy_max / a_xy;

  const double a_norm = a_des.norm();
  const Eigen::Vector3d z_des = a_des / a_norm;
  // Thrust projected on the current thrust axis: no thrust is wasted while the attitude catches up.
  cmd.c_mps2 = std::clamp(a_des.dot(R_WB.col(2)), p.c_min_mps2, p.c_max_mps2);

  // Desired attitude: z from the thrust, x in the plane spanned by z and the heading x_C.
  const Eigen::Vector3d x_C(std::cos(ref.yaw_rad), std::sin(ref.yaw_rad), 0.0);
  const Eigen::Vector3d y_C(-std::sin(ref.yaw_rad), std::cos(ref.yaw_rad), 0.0);
  const Eigen::Vector3d y_des = z_des.cross(x_C).normalized();  // |.| >= cos(max tilt) > 0
  const Eigen::Vector3d x_des = y_des.cross(z_des);
  Eigen::Matrix3d R_des;
  R_des << x_des, y_des, z_des;

  // Tilt-prioritized error (reduced attitude first, then yaw about the new z): the minimal
  // rotation R_tilt taking the body z onto z_des, expressed in B, has no z component; the rest,
  // R_mid^T R_des with R_mid = R_WB R_tilt, is a pure rotation about z (the yaw error).
  const Eigen::Vector3d z_des_B = R_WB.transpose() * z_des;
  const Eigen::Vector3d axis_B(-z_des_B.y(), z_des_B.x(), 0.0);  // e_z x z_des_B
  const double sin_tilt = axis_B.norm();
  const double tilt = std::atan2(sin_tilt, z_des_B.z());
  Eigen::Vector3d tilt_B = Eigen::Vector3d::Zero();
  Eigen::Matrix3d R_tilt = Eigen::Matrix3d::Identity();
  if (sin_tilt > 1e-12) {
    tilt_B = axis_B * (tilt / sin_tilt);
    R_tilt = Eigen::AngleAxisd(tilt, axis_B / sin_tilt).toRotationMatrix();
  }
  const Eigen::Matrix3d R_yaw = (R_WB * R_tilt).transpose() * R_des;
  const double yaw_err = std::atan2(R_yaw(1, 0), R_yaw(0, 0));
  Eigen::Vector3d omega_B(p.k_tilt * tilt_B.x(), p.k_tilt * tilt_B.y(), p.k_yaw * yaw_err);

  // Feed-forward from jerk: z_des_dot = h = (j - (z.j) z)/|a_des| = omega_y x_B - omega_x y_B.
  // The yaw rate follows from differentiating x_C . y_B = 0 (y_B is built perpendicular to x_C):
  //   psi_dot y_C.y_B + omega_x x_C.z_B - omega_z x_C.x_B = 0.
  const Eigen::Vector3d h = (ref.j_W - z_des.dot(ref.j_W) * z_des) / a_norm;
  const double omega_x_ff = -h.dot(y_des);
  const double omega_y_ff = h.dot(x_des);
  const double xc_xb = x_C.dot(x_des);  // >= cos(max tilt) by construction of x_des
  const double omega_z_ff =
      (ref.yaw_rate_radps * y_C.dot(y_des) + omega_x_ff * x_C.dot(z_des)) / xc_xb;
  omega_B += Eigen::Vector3d(omega_x_ff, omega_y_ff, omega_z_ff);

  // Rate limits: roll/pitch as a vector (keeps the tilt axis), yaw on its own.
  const double w_xy = omega_B.head<2>().norm();
  if (w_xy > p.max_rate_radps) omega_B.head<2>() *= p.max_rate_radps / w_xy;
  omega_B.z() = std::clamp(omega_B.z(), -p.max_rate_radps, p.max_rate_radps);
  cmd.omega_B_des = omega_B;
  cmd.omega_dot_B_des.setZero();
  return cmd;
}

}  // namespace swiftlet::control
