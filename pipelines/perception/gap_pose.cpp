// SPDX-License-Identifier: Apache-2.0
#include "pipelines/perception/gap_pose.hpp"

namespace swiftlet::perception {

GapPose::GapPose(const GapPoseParams& params, const msg::CameraDescription& camera, const msg::GapDescription& gap)
    : params_(params), T_CB_(camera.T_BC().inverse()) {
  T_WG_.linear() = gap.R_WG();
  T_WG_.translation() = gap.center_W;
}

msg::PoseMeasurement GapPose::body_pose(const GapDetection& found, const msg::Header& header) const {
  const Eigen::Isometry3d T_WB = T_WG_ * found.T_CG.inverse() * T_CB_;
  msg::PoseMeasurement z;
  z.header = header;
  z.p_WB = T_WB.translation();
  z.q_WB = Eigen::Quaterniond(T_WB.linear()).normalized();
  z.sigma_p_m = params_.sigma_p_min_m + params_.sigma_p_per_m * found.T_CG.translation().norm();
  z.sigma_q_rad = params_.sigma_q_rad;
  z.has_attitude = true;
  return z;
}

}  // namespace swiftlet::perception
