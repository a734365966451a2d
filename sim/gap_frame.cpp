// SPDX-License-Identifier: Apache-2.0
#include "sim/gap_frame.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace swiftlet::sim {

std::vector<Eigen::Vector3d> vehicle_extent_points_B(const msg::VehicleDescription& v, int points_per_disk) {
  std::vector<Eigen::Vector3d> pts;
  const double l = v.l_pivot_m, b = v.b_arm_m;
  const auto& t = v.theta_rad;
  // Rotor axes as documented in core/msg/vehicle.hpp (E.12).
  const std::array<Eigen::Vector2d, 4> r{Eigen::Vector2d(l + b * std::cos(t[0]), l + b * std::sin(t[0])),
                                         Eigen::Vector2d(l + b * std::sin(t[1]), -l - b * std::cos(t[1])),
                                         Eigen::Vector2d(-l - b * std::cos(t[2]), -l - b * std::sin(t[2])),
                                         Eigen::Vector2d(-l - b * std::sin(t[3]), l + b * std::cos(t[3]))};
  for (int i = 0; i < 4; ++i) {
    const double z = (i % 2 == 0 ? 1.0 : -1.0) * v.rotor_z_offset_m + v.h_mot_m;
    pts.emplace_back(r[static_cast<size_t>(i)].x(), r[static_cast<size_t>(i)].y(), z);
    for (int k = 0; k < points_per_disk; ++k) {
      const double a = 2.0 * std::numbers::pi * k / points_per_disk;
      pts.emplace_back(r[static_cast<size_t>(i)].x() + v.r_rot_m * std::cos(a),
                       r[static_cast<size_t>(i)].y() + v.r_rot_m * std::sin(a), z);
    }
  }
  const double hl = 0.5 * v.l_body_m, hh = 0.5 * v.h_body_m;
  for (int sx : {-1, 1})
    for (int sy : {-1, 1})
      for (int sz : {-1, 1}) pts.emplace_back(sx * hl, sy * hl, sz * hh);
  return pts;
}

GapCollisionMonitor::GapCollisionMonitor(const msg::GapDescription& gap, std::vector<Eigen::Vector3d> points_B)
    : gap_(gap), R_WG_(gap.R_WG()), points_B_(std::move(points_B)), prev_G_(points_B_.size()) {}

double GapCollisionMonitor::plane_distance(const Eigen::Vector3d& p_WB) const {
  return (R_WG_.transpose() * (p_WB - gap_.center_W)).z();
}

void GapCollisionMonitor::update(const Eigen::Vector3d& p_WB, const Eigen::Quaterniond& q_WB) {
  const Eigen::Matrix3d R_GB = R_WG_.transpose() * q_WB.toRotationMatrix();
  const Eigen::Vector3d origin_G = R_WG_.transpose() * (p_WB - gap_.center_W);
  const double hw = 0.5 * gap_.width_m, hh = 0.5 * gap_.height_m;
  const double ow = hw + gap_.frame_border_m, oh = hh + gap_.frame_border_m;
  for (size_t i = 0; i < points_B_.size(); ++i) {
    const Eigen::Vector3d p_G = origin_G + R_GB * points_B_[i];
    if (has_prev_ && (prev_G_[i].z() > 0.0) != (p_G.z() > 0.0)) {
      // Crossing point of the segment with the plane (1 ms steps: a straight segment is exact enough).
      const double s = prev_G_[i].z() / (prev_G_[i].z() - p_G.z());
      const Eigen::Vector3d c = prev_G_[i] + s * (p_G - prev_G_[i]);
      const bool inside_outer = std::abs(c.x()) <= ow && std::abs(c.y()) <= oh;
      if (inside_outer) {
        const double clearance = std::min(hw - std::abs(c.x()), hh - std::abs(c.y()));
        min_clearance_m_ = std::min(min_clearance_m_, clearance);
        if (clearance < 0.0) collided_ = true;
      }
    }
    prev_G_[i] = p_G;
  }
  if (has_prev_ && (prev_origin_G_.z() > 0.0) != (origin_G.z() > 0.0)) {
    const double s = prev_origin_G_.z() / (prev_origin_G_.z() - origin_G.z());
    const Eigen::Vector3d c = prev_origin_G_ + s * (origin_G - prev_origin_G_);
    if (std::abs(c.x()) < hw && std::abs(c.y()) < hh) passed_ = true;
  }
  prev_origin_G_ = origin_G;
  has_prev_ = true;
}

}  // namespace swiftlet::sim
