// SPDX-License-Identifier: Apache-2.0
#include "sim/gap_frame.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace swiftlet::sim {

GapCollisionMonitor::GapCollisionMonitor(const msg::GapDescription& gap, std::vector<Eigen::Vector3d> points_B)
    : gap_(gap), R_WG_(gap.R_WG()), points_B_(std::move(points_B)), prev_G_(points_B_.size()) {}

double GapCollisionMonitor::plane_distance(const Eigen::Vector3d& p_WB) const {
  return (R_WG_.transpose() * (p_WB - gap_.center_W)).z();
}

void GapCollisionMonitor::set_points_B(const std::vector<Eigen::Vector3d>& points_B) {
  if (points_B.size() == points_B_.size()) points_B_ = points_B;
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
