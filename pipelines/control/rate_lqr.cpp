// SPDX-License-Identifier: Apache-2.0
#include "pipelines/control/rate_lqr.hpp"

#include <cmath>

#include <Eigen/Geometry>
#include <Eigen/LU>

namespace swiftlet::control {

void RateLqr::linear_model(const Eigen::Matrix3d& J_B, double alpha_s, Matrix6d& A,
                           Matrix63d& B) {
  A.setZero();
  A.topRightCorner<3, 3>() = J_B.inverse();
  A.bottomRightCorner<3, 3>() = -Eigen::Matrix3d::Identity() / alpha_s;
  B.setZero();
  B.bottomRows<3>() = Eigen::Matrix3d::Identity() / alpha_s;
}

bool RateLqr::init(const Eigen::Matrix3d& J_B, double alpha_s, const RateLqrParams& params) {
  initialized_ = false;
  if (!(alpha_s > 0.0) || !std::isfinite(alpha_s)) return false;
  alpha_s_ = alpha_s;
  Q_.setZero();
  Q_.diagonal() << params.q_omega, params.q_tau;
  R_ = params.r_tau.asDiagonal();
  initialized_ = solve(J_B, false);
  return initialized_;
}

bool RateLqr::set_inertia(const Eigen::Matrix3d& J_B) {
  if (!initialized_) return false;
  return solve(J_B, true) || solve(J_B, false);
}

bool RateLqr::solve(const Eigen::Matrix3d& J_B, bool warm) {
  if (!J_B.allFinite() || std::abs(J_B.determinant()) < 1e-18) {
    last_solve_ = CareResult{};
    last_solve_.status = CareStatus::kInvalidInput;
    return false;
  }
  Matrix6d A;
  Matrix63d B;
  linear_model(J_B, alpha_s_, A, B);
  Matrix6d P = P_;
  last_solve_ = warm ? solve_care_warm(A, B, Q_, R_, P) : solve_care_cold(A, B, Q_, R_, P);
  if (!last_solve_.success()) return false;
  P_ = P;
  J_B_ = J_B;
  K_ = -R_.inverse() * B.transpose() * P_;
  return true;
}

Eigen::Vector3d RateLqr::torque_command(const Eigen::Vector3d& omega_des_B,
                                        const Eigen::Vector3d& omega_dot_des_B,
                                        const Eigen::Vector3d& omega_hat_B,
                                        const Eigen::Vector3d& tau_hat_B) const {
  const Eigen::Vector3d J_omega_dot_des = J_B_ * omega_dot_des_B;
  const Eigen::Vector3d tau_ref = omega_des_B.cross(J_B_ * omega_des_B) + J_omega_dot_des;
  Eigen::Matrix<double, 6, 1> s_err;
  s_err << omega_hat_B - omega_des_B, tau_hat_B - tau_ref;
  return K_ * s_err + omega_hat_B.cross(J_B_ * omega_hat_B) + J_omega_dot_des;
}

}  // namespace swiftlet::control
