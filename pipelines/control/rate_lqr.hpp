// SPDX-License-Identifier: Apache-2.0
// Morphology-aware body-rate LQR (App. E.3.2): linear model E.7 from J_B and the motor time
// constant alpha, gains K = -R^-1 B^T P from the CARE (E.10), control law E.9. Inputs: desired
// rates and their derivative, gyro rates, estimated torque; output: desired body torque, N m.
// Gains are recomputed (warm-started) whenever the inertia changes, e.g. while folding.
#pragma once
#include <Eigen/Core>

#include "pipelines/control/care_solver.hpp"

namespace swiftlet::control {

struct RateLqrParams {
  // Per body axis; Q = diag(q_omega, q_tau), R = diag(r_tau) of E.8. Defaults tuned on the 580 g
  // foldable vehicle (J ~ 2e-3 kg m²): closed-loop poles ~ -41 +- 24i rad/s, a 2 rad/s roll step
  // settles to 5 % in ~80 ms without saturating the 4 N rotors.
  Eigen::Vector3d q_omega = Eigen::Vector3d(0.02, 0.02, 0.02);
  Eigen::Vector3d q_tau = Eigen::Vector3d(1.0, 1.0, 1.0);
  Eigen::Vector3d r_tau = Eigen::Vector3d(1.0, 1.0, 1.0);

  template <class V> void visit(V& v) {
    v.num("q_omega", q_omega, 1e-9, 1e9, "LQR weight on body-rate error (E.8), (rad/s)^-2");
    v.num("q_tau", q_tau, 1e-9, 1e9, "LQR weight on torque error (E.8), (N m)^-2");
    v.num("r_tau", r_tau, 1e-9, 1e9, "LQR weight on torque command (E.8), (N m)^-2");
  }
};

class RateLqr {
 public:
  // E.7: s = [omega; tau], u = tau_des, linearized at omega = 0, tau = 0.
  static void linear_model(const Eigen::Matrix3d& J_B, double alpha_s, Matrix6d& A, Matrix63d& B);

  // Cold Riccati solve. Returns false (and stays uninitialized) on failure.
  bool init(const Eigen::Matrix3d& J_B, double alpha_s, const RateLqrParams& params);
  // New inertia (morphology change): Newton–Kleinman from the current P, cold solve if that
  // fails. Returns false and keeps the previous inertia and gains if both fail.
  bool set_inertia(const Eigen::Matrix3d& J_B);

  // E.9 with K = -R^-1 B^T P acting on (s_hat - s_ref):
  //   tau_des = K [omega_hat - omega_des; tau_hat - tau_ref] + omega_hat x J omega_hat
  //             + J omega_dot_des,
  // tau_ref = omega_des x J omega_des + J omega_dot_des: the torque that keeps the plant on the
  // reference (E.4 evaluated at the reference), so s_ref = [omega_des; tau_ref] is a consistent
  // equilibrium pair of the plant and the feedback vanishes exactly on the reference; evaluating
  // it at omega_hat instead would let gyro noise enter the reference.
  Eigen::Vector3d torque_command(const Eigen::Vector3d& omega_des_B,
                                 const Eigen::Vector3d& omega_dot_des_B,
                                 const Eigen::Vector3d& omega_hat_B,
                                 const Eigen::Vector3d& tau_hat_B) const;

  bool initialized() const { return initialized_; }
  const Eigen::Matrix<double, 3, 6>& gain() const { return K_; }
  const Matrix6d& riccati_solution() const { return P_; }
  const Eigen::Matrix3d& inertia() const { return J_B_; }
  const CareResult& last_solve() const { return last_solve_; }

 private:
  bool solve(const Eigen::Matrix3d& J_B, bool warm);

  Eigen::Matrix3d J_B_ = Eigen::Matrix3d::Identity();
  double alpha_s_ = 0.03;
  Matrix6d Q_ = Matrix6d::Identity();
  Eigen::Matrix3d R_ = Eigen::Matrix3d::Identity();
  Matrix6d P_ = Matrix6d::Zero();
  Eigen::Matrix<double, 3, 6> K_ = Eigen::Matrix<double, 3, 6>::Zero();
  CareResult last_solve_;
  bool initialized_ = false;
};

}  // namespace swiftlet::control
