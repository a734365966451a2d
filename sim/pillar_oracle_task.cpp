// SPDX-License-Identifier: Apache-2.0
#include "sim/pillar_oracle_task.hpp"

namespace swiftlet::sim {

void PillarOracleTask::step(const Tick& tick) {
  msg::StateEstimate x;
  while (truth_.pop(x)) {
    newest_ = x;
    have_truth_ = true;
  }
  if (!have_truth_) return;
  Eigen::Isometry3d T_WB = Eigen::Isometry3d::Identity();
  T_WB.linear() = newest_.q_WB.toRotationMatrix();
  T_WB.translation() = newest_.p_WB;
  msg::ObstacleDetection d;
  d.header.stamp_ns = newest_.header.stamp_ns;
  d.camera = 0;
  const msg::ObstacleObservation o = pillar_observation(pillar_, newest_.p_WB, T_WB * T_BC_);
  Eigen::Vector2d px;
  const bool in_view = camera_.project(o.p_C, 0.05, px) && px.x() >= 0.0 && px.y() >= 0.0 &&
                       px.x() < camera_.width_px && px.y() < camera_.height_px;
  if (in_view && pillar_gap_m(pillar_, newest_.p_WB) <= pillar_.range_m) {
    d.obstacles[0] = o;
    d.obstacles[0].centroid_px = d.obstacles[0].rect_center_px = px;
    d.count = 1;
    ++detections_;
    if (first_seen_ns_ < 0) first_seen_ns_ = d.header.stamp_ns;
  }
  out_.publish(tick.now_ns, d);
}

}  // namespace swiftlet::sim
