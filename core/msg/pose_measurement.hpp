// SPDX-License-Identifier: Apache-2.0
#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>

#include "core/msg/header.hpp"

namespace swiftlet::msg {

// A pose of the body in W from an external source (VIO, gap PnP, tag). header.stamp_ns is the
// capture time; the message usually arrives later (latency), which the EKF handles.
struct PoseMeasurement {
  Header header;
  Eigen::Vector3d p_WB = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q_WB = Eigen::Quaterniond::Identity();
  double sigma_p_m = 0.01;    // 1-sigma position noise per axis
  double sigma_q_rad = 0.01;  // 1-sigma attitude noise per axis (small-angle)
  bool has_attitude = true;   // false: position-only update
};

}  // namespace swiftlet::msg
