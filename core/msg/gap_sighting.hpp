// SPDX-License-Identifier: Apache-2.0
// A gap seen by the forward camera, expressed in W: where its opening is, how it is turned and how
// large it is (the gap detector with measure_size, composed with the vehicle's estimate at the
// frame's capture time). The foldable's mission chooses its morphology from these (E.4.4).
// Conventions as GapDescription: x_G along the long side (width), y_G the short one, z_G the
// normal pointing away from the camera.
#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>

#include "core/msg/header.hpp"

namespace swiftlet::msg {

struct GapSighting {
  Header header;                                   // the frame's capture time
  Eigen::Vector3d center_W = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q_WG = Eigen::Quaterniond::Identity();
  double width_m = 0.0;   // the opening's long side
  double height_m = 0.0;  // its short side
  double distance_m = 0.0;        // camera to the gap's centre
  double reprojection_px = 0.0;   // RMS over the pattern's 8 corners
};

}  // namespace swiftlet::msg
