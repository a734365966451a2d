// SPDX-License-Identifier: Apache-2.0
#pragma once
#include <Eigen/Core>

#include "core/msg/header.hpp"

namespace swiftlet::msg {

// A flat-output reference sample (position, its derivatives, yaw) for the position controller.
struct ReferenceState {
  Header header;
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d a_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d j_W = Eigen::Vector3d::Zero();
  double yaw_rad = 0.0;
  double yaw_rate_radps = 0.0;
};

// Mission -> controller: a polynomial segment p(t) = sum_k c_k t^k / (t in s since t0_ns),
// valid for [t0, t0 + duration]; past the end it holds the end state. Publishing segments
// rather than samples lets the 100 Hz controller sample a 50 Hz mission's plan smoothly.
struct ReferenceSegment {
  Header header;
  int64_t t0_ns = 0;
  double duration_s = 0.0;
  Eigen::Matrix<double, 3, 6> coeffs = Eigen::Matrix<double, 3, 6>::Zero();  // per axis, t^0..t^5
  double yaw0_rad = 0.0;
  double yaw1_rad = 0.0;  // yaw moves linearly from yaw0 to yaw1 over the segment
  bool armed = false;     // false: motors off (before take-off, after touch-down)
  // Perception objective for the perception-aware MPC (App. B.4): keep poi_W centred in the
  // camera image. heading_free: the mission gives no heading, yaw is the MPC's to choose (B.5.2).
  Eigen::Vector3d poi_W = Eigen::Vector3d::Zero();
  bool has_poi = false;
  bool heading_free = false;
};

}  // namespace swiftlet::msg
