// SPDX-License-Identifier: Apache-2.0
// What the avoidance (the dodge task, D.3.2) tells the mission and the log after every obstacle
// update: whether the Dodge overlay is on, the velocity it commands and how near the nearest
// tracked obstacle is. The mission shows the overlay as its mode; the rate loop takes the
// overlay's rate commands from their own channel, not from this.
#pragma once
#include <cstdint>

#include <Eigen/Core>

#include "core/msg/header.hpp"

namespace swiftlet::msg {

struct AvoidanceStatus {
  Header header;
  bool active = false;
  uint8_t tracks = 0;         // obstacles tracked
  double min_eta_m = 1e9;     // nearest ellipsoid surface minus the vehicle radius (1e9: none)
  double max_force_mps = 0.0; // strongest repulsive term (D.19)
  Eigen::Vector3d v_cmd_W = Eigen::Vector3d::Zero();
  // The newest detection's age on arrival (runtime clock): the obstacle pipeline's latency from
  // its newest event to the avoidance (-1: no detection). The speed governor's input (App. C).
  int64_t perception_latency_ns = -1;
};

}  // namespace swiftlet::msg
