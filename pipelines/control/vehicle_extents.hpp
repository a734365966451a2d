// SPDX-License-Identifier: Apache-2.0
// The vehicle's outer extents for an arm configuration, as points in B: each propeller disk's hub
// and rim (E.12's rotor positions, at the rotor's height), and the central body's box corners.
// What the simulator checks against a gap frame, and what the morphology selection fits into a
// detected gap.
#pragma once
#include <array>
#include <vector>

#include <Eigen/Core>

#include "core/msg/vehicle.hpp"

namespace swiftlet::control {

std::vector<Eigen::Vector3d> vehicle_extent_points_B(const msg::VehicleDescription& v, const std::array<double, 4>& theta_rad,
                                                     int points_per_disk = 16);

}  // namespace swiftlet::control
