// SPDX-License-Identifier: Apache-2.0
#pragma once
#include <cstdint>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "core/msg/header.hpp"

namespace swiftlet::msg {

// What the estimator's health monitor says of an estimate (estimation::EstimatorHealthMonitor).
enum class EstimatorHealth : uint8_t {
  Healthy = 0,    // pose updates applied, small position uncertainty
  DeadReckoning,  // the IMU alone for a short while: the position drifts but can be held
  Lost,           // position and velocity not to be flown on; the attitude still is
};

inline const char* to_string(EstimatorHealth h) {
  switch (h) {
    case EstimatorHealth::Healthy: return "Healthy";
    case EstimatorHealth::DeadReckoning: return "DeadReckoning";
    case EstimatorHealth::Lost: return "Lost";
  }
  return "?";
}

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
  // Set by the EKF task's monitor (ground truth and oracles: Healthy). Not recorded.
  EstimatorHealth health = EstimatorHealth::Healthy;
};

}  // namespace swiftlet::msg
