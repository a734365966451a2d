// SPDX-License-Identifier: Apache-2.0
#include "pipelines/planning/gap_camera_yaw.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

namespace swiftlet::planning {

namespace {
constexpr double kParallelEps = 1e-12;

// Some unit vector orthogonal to unit z (used only when d carries no direction information).
Eigen::Vector3d any_orthogonal(const Eigen::Vector3d& z) {
  const Eigen::Vector3d helper = std::abs(z.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  return helper.cross(z).normalized();
}
}  // namespace

Eigen::Vector3d optimal_optical_axis(const Eigen::Vector3d& d_W, const Eigen::Vector3d& z_b_W, double k) {
  const Eigen::Vector3d d_perp = d_W - d_W.dot(z_b_W) * z_b_W;
  const double n = d_perp.norm();
  const Eigen::Vector3d h = n > kParallelEps * d_W.norm() ? Eigen::Vector3d(d_perp / n) : any_orthogonal(z_b_W);
  return std::sqrt(std::max(0.0, 1.0 - k * k)) * h + k * z_b_W;
}

double min_camera_angle(const Eigen::Vector3d& d_W, const Eigen::Vector3d& z_b_W, double k) {
  const double dz = d_W.dot(z_b_W);
  const double n2 = d_W.squaredNorm();
  // ‖d⊥‖ = sqrt(‖d‖² − ⟨d, z_b⟩²) avoids forming d⊥.
  const double c = (std::sqrt(std::max(0.0, 1.0 - k * k)) * std::sqrt(std::max(0.0, n2 - dz * dz)) + k * dz) /
                   std::sqrt(n2);
  return std::acos(std::clamp(c, -1.0, 1.0));
}

double camera_yaw(const Eigen::Vector3d& d_W, const Eigen::Vector3d& z_b_W, const Eigen::Vector3d& r3_B,
                  double fallback_yaw_rad) {
  const Eigen::Vector3d d_perp = d_W - d_W.dot(z_b_W) * z_b_W;
  const double n = d_perp.norm();
  const double c_xy = std::hypot(r3_B.x(), r3_B.y());
  if (n <= kParallelEps * d_W.norm() || c_xy <= kParallelEps || std::abs(z_b_W.z()) <= kParallelEps) {
    return fallback_yaw_rad;
  }
  // The camera's direction in the body xy plane, at azimuth φ_c from x_B, must point along d⊥:
  // x_B = cos φ_c ĥ − sin φ_c (z_b × ĥ).
  const Eigen::Vector3d h = d_perp / n;
  const double cphi = r3_B.x() / c_xy, sphi = r3_B.y() / c_xy;
  const Eigen::Vector3d x_B = cphi * h - sphi * z_b_W.cross(h);
  // x_B is the projection of x_C onto the plane ⟂ z_b, so x_C ∝ x_B − (x_B.z / z_b.z) z_b.
  const double s = z_b_W.z() > 0.0 ? 1.0 : -1.0;
  return std::atan2(s * (x_B.y() * z_b_W.z() - x_B.z() * z_b_W.y()), s * (x_B.x() * z_b_W.z() - x_B.z() * z_b_W.x()));
}

Eigen::Matrix3d attitude_from_thrust_and_yaw(const Eigen::Vector3d& z_b_W, double yaw_rad) {
  const Eigen::Vector3d x_C(std::cos(yaw_rad), std::sin(yaw_rad), 0.0);
  const Eigen::Vector3d y_B = z_b_W.cross(x_C).normalized();
  Eigen::Matrix3d R;
  R.col(0) = y_B.cross(z_b_W);
  R.col(1) = y_B;
  R.col(2) = z_b_W;
  return R;
}

}  // namespace swiftlet::planning
