// SPDX-License-Identifier: Apache-2.0
#include "pipelines/control/vehicle_extents.hpp"

#include <cmath>
#include <numbers>

#include "pipelines/control/morphology_model.hpp"

namespace swiftlet::control {

std::vector<Eigen::Vector3d> vehicle_extent_points_B(const msg::VehicleDescription& v, const std::array<double, 4>& theta_rad,
                                                     int points_per_disk) {
  std::vector<Eigen::Vector3d> pts;
  pts.reserve(4 * static_cast<size_t>(points_per_disk + 1) + 8);
  for (int i = 0; i < 4; ++i) {
    const auto k = static_cast<size_t>(i);
    const Eigen::Vector3d hub = arm_pivot_B(i, v.l_pivot_m) + v.b_arm_m * arm_direction_B(i, theta_rad[k]) +
                                Eigen::Vector3d(0.0, 0.0, (i % 2 == 0 ? 1.0 : -1.0) * v.rotor_z_offset_m + v.h_mot_m);
    pts.push_back(hub);
    for (int j = 0; j < points_per_disk; ++j) {
      const double a = 2.0 * std::numbers::pi * j / points_per_disk;
      pts.push_back(hub + v.r_rot_m * Eigen::Vector3d(std::cos(a), std::sin(a), 0.0));
    }
  }
  const double hl = 0.5 * v.l_body_m, hh = 0.5 * v.h_body_m;
  for (int sx : {-1, 1})
    for (int sy : {-1, 1})
      for (int sz : {-1, 1}) pts.emplace_back(sx * hl, sy * hl, sz * hh);
  return pts;
}

}  // namespace swiftlet::control
