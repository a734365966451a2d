// SPDX-License-Identifier: Apache-2.0
#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>

#include "core/msg/header.hpp"

namespace swiftlet::msg {

// Vehicle state estimate (EKF output, or ground truth in oracle/test setups).
struct StateEstimate {
  Header header;
  Eigen::Vector3d p_WB = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_WB = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q_WB = Eigen::Quaterniond::Identity();
  Eigen::Vector3d omega_B = Eigen::Vector3d::Zero();  // bias-corrected gyro
  Eigen::Vector3d b_a = Eigen::Vector3d::Zero();      // accelerometer bias, m/s²
  Eigen::Vector3d b_g = Eigen::Vector3d::Zero();      // gyro bias, rad/s
  Eigen::Vector3d sigma_p = Eigen::Vector3d::Zero();  // 1-sigma position uncertainty
  bool valid = false;
};

}  // namespace swiftlet::msg
