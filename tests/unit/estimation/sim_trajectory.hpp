// SPDX-License-Identifier: Apache-2.0
// Test helper: a smooth analytic 3-D trajectory (sums of sinusoids in position, ZYX Euler
// angles with yaw turning) with exact velocity, acceleration and body rates, from which the
// EKF tests synthesize IMU samples and pose measurements.
#pragma once
#include <cmath>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace swiftlet::estimation::test {

struct TruthSample {
  Eigen::Vector3d p_WB, v_WB, a_WB;
  Eigen::Quaterniond q_WB;
  Eigen::Vector3d omega_B;
};

inline TruthSample truth_at(double t) {
  TruthSample s;
  // Position: per axis A sin(w t + phi) + offset.
  const Eigen::Vector3d A(2.0, 1.5, 0.5), w(0.8, 0.6, 1.1), phi(0.0, 0.5, 0.0), c(0.0, 0.0, 1.0);
  for (int k = 0; k < 3; ++k) {
    const double arg = w[k] * t + phi[k];
    s.p_WB[k] = c[k] + A[k] * std::sin(arg);
    s.v_WB[k] = A[k] * w[k] * std::cos(arg);
    s.a_WB[k] = -A[k] * w[k] * w[k] * std::sin(arg);
  }
  // Attitude q = Rz(yaw) Ry(pitch) Rx(roll).
  const double yaw = 0.4 * t + 0.3 * std::sin(0.5 * t);
  const double yaw_d = 0.4 + 0.15 * std::cos(0.5 * t);
  const double pitch = 0.15 * std::sin(0.9 * t);
  const double pitch_d = 0.135 * std::cos(0.9 * t);
  const double roll = 0.1 * std::sin(1.3 * t + 0.2);
  const double roll_d = 0.13 * std::cos(1.3 * t + 0.2);
  const Eigen::AngleAxisd Rz(yaw, Eigen::Vector3d::UnitZ());
  const Eigen::AngleAxisd Ry(pitch, Eigen::Vector3d::UnitY());
  const Eigen::AngleAxisd Rx(roll, Eigen::Vector3d::UnitX());
  s.q_WB = Eigen::Quaterniond(Rz * Ry * Rx);
  // R^T dR/dt = [omega_B]x with R = Rz Ry Rx gives
  // omega_B = roll_d e_x + Rx^T pitch_d e_y + (Ry Rx)^T yaw_d e_z.
  const Eigen::Matrix3d Rx_m = Rx.toRotationMatrix();
  const Eigen::Matrix3d Ry_m = Ry.toRotationMatrix();
  s.omega_B = roll_d * Eigen::Vector3d::UnitX() +
              Rx_m.transpose() * (pitch_d * Eigen::Vector3d::UnitY()) +
              (Ry_m * Rx_m).transpose() * (yaw_d * Eigen::Vector3d::UnitZ());
  return s;
}

}  // namespace swiftlet::estimation::test
