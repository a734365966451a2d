// SPDX-License-Identifier: Apache-2.0
// A detected target's position in W (landing pad from its tag, F.2.2), stamped with the capture
// time of the image it came from; the detector task publishes one per detection.
#pragma once
#include <Eigen/Core>

#include "core/msg/header.hpp"

namespace swiftlet::msg {

struct TargetDetection {
  Header header;
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();
  double distance_m = 0.0;         // camera to target
  double reprojection_px = 0.0;    // PnP reprojection RMS
  int id = -1;                     // tag id
};

}  // namespace swiftlet::msg
