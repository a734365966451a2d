// SPDX-License-Identifier: Apache-2.0
// From a gap detection (the gap's pose in the camera frame, A.3.1) to the body pose in W that the
// EKF fuses: T_WB = T_WG T_CG^-1 T_BC^-1, through the gap's pose in W and the camera mounting.
// W here is anchored on the gap: the mission plans against the gap's pose in W, so the estimate
// the detections give is the vehicle's state relative to the gap expressed in W; the gap's
// inclination relative to gravity is the only prior. The measurement noise grows with range
// (sigma_p_per_m; the detector's pose error is ~0.5 % of the distance up to 4 m, measured on
// rendered frames). Pure and allocation-free.
#pragma once
#include <Eigen/Geometry>

#include "core/msg/camera.hpp"
#include "core/msg/gap_description.hpp"
#include "core/msg/header.hpp"
#include "core/msg/pose_measurement.hpp"
#include "pipelines/perception/gap_detector.hpp"

namespace swiftlet::perception {

struct GapPoseParams {
  double sigma_p_min_m = 0.005;  // position noise floor, 1-sigma per axis
  double sigma_p_per_m = 0.01;   // plus this per metre of camera-to-gap distance
  double sigma_q_rad = 0.02;     // attitude noise, 1-sigma per axis

  template <class V> void visit(V& v) {
    v.num("sigma_p_min_m", sigma_p_min_m, 1e-5, 10.0, "gap pose position noise floor, m");
    v.num("sigma_p_per_m", sigma_p_per_m, 0.0, 10.0, "gap pose position noise per metre of range");
    v.num("sigma_q_rad", sigma_q_rad, 1e-5, 3.0, "gap pose attitude noise, rad");
  }
};

class GapPose {
 public:
  GapPose(const GapPoseParams& params, const msg::CameraDescription& camera, const msg::GapDescription& gap);
  // The body pose in W at the frame's capture time (`header`), with its noise.
  msg::PoseMeasurement body_pose(const GapDetection& found, const msg::Header& header) const;

 private:
  GapPoseParams params_;
  Eigen::Isometry3d T_WG_ = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d T_CB_ = Eigen::Isometry3d::Identity();
};

}  // namespace swiftlet::perception
