// SPDX-License-Identifier: Apache-2.0
// SO(3) helpers of the error-state EKF: skew matrix, exponential and logarithm maps between
// rotation vectors and unit quaternions (Sola 2017, §2.4 and §4.4). Hamilton convention,
// q = Exp(theta) rotates by |theta| about theta/|theta|.
#pragma once
#include <cmath>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace swiftlet::estimation {

inline Eigen::Matrix3d skew(const Eigen::Vector3d& w) {
  Eigen::Matrix3d s;
  s << 0.0, -w.z(), w.y(), w.z(), 0.0, -w.x(), -w.y(), w.x(), 0.0;
  return s;
}

inline Eigen::Quaterniond exp_quat(const Eigen::Vector3d& theta) {
  const double angle = theta.norm();
  if (angle < 1e-8) {
    // Second-order Taylor terms keep the result unit-norm to machine precision near zero.
    const Eigen::Vector3d h = 0.5 * theta;
    return Eigen::Quaterniond(1.0 - 0.5 * h.squaredNorm(), h.x(), h.y(), h.z()).normalized();
  }
  const double s = std::sin(0.5 * angle) / angle;
  return Eigen::Quaterniond(std::cos(0.5 * angle), s * theta.x(), s * theta.y(), s * theta.z());
}

// Rotation vector of the shortest rotation represented by q (q and -q give the same result).
inline Eigen::Vector3d log_quat(const Eigen::Quaterniond& q_in) {
  Eigen::Quaterniond q = q_in.normalized();
  if (q.w() < 0.0) q.coeffs() = -q.coeffs();
  const double n = q.vec().norm();
  if (n < 1e-12) return 2.0 * q.vec();
  return (2.0 * std::atan2(n, q.w()) / n) * q.vec();
}

}  // namespace swiftlet::estimation
