// SPDX-License-Identifier: Apache-2.0
#pragma once
#include <Eigen/Core>

#include "core/msg/header.hpp"

namespace swiftlet::msg {

// One IMU reading in the body frame B (x forward, y left, z up).
struct ImuSample {
  Header header;
  Eigen::Vector3d f_B = Eigen::Vector3d::Zero();      // specific force a - g, m/s² (≈ +9.81 z at rest)
  Eigen::Vector3d omega_B = Eigen::Vector3d::Zero();  // angular velocity, rad/s
};

}  // namespace swiftlet::msg
