// SPDX-License-Identifier: Apache-2.0
#include "sim/sim_landing_sensors_task.hpp"

#include "sim/camera_frames.hpp"

namespace swiftlet::sim {

void SimLandingSensorsTask::step(const Tick& tick) {
  if (ch_.truth_in.pop_latest(truth_)) have_truth_ = true;
  if (!have_truth_) return;
  const double t = ns_to_s(tick.now_ns);
  const PlatformState pad = world_.platform.at(t);
  Eigen::Isometry3d T_WP = Eigen::Isometry3d::Identity();
  T_WP.translate(pad.p_W);
  T_WP.rotate(Eigen::AngleAxisd(pad.theta_rad, Eigen::Vector3d::UnitZ()));
  world_.scene.planes[static_cast<size_t>(world_.pad_plane)].T_WP = T_WP;

  msg::RangeSample range;
  if (world_.rangefinder.sample(tick.now_ns, truth_.p_WB, truth_.q_WB, &pad, world_.pad_size_m,
                                range)) {
    ch_.range_out.push(range);
  }

  if (tick.now_ns < next_frame_ns_) return;
  next_frame_ns_ = tick.now_ns + camera_period_ns_;
  Eigen::Isometry3d T_WB = Eigen::Isometry3d::Identity();
  T_WB.translate(truth_.p_WB);
  T_WB.rotate(truth_.q_WB);
  const CameraRenderer& cam = world_.camera;
  const Eigen::Isometry3d T_WC = CameraRenderer::T_WC(T_WB, cam.camera());
  if (blackout_.gap_s > 0.0) {
    if (first_in_view_ns_ < 0) {
      const Eigen::Vector3d p_C = T_WC.inverse() * pad.p_W;
      const msg::CameraDescription& c = cam.camera();
      if (c.in_fov(p_C) && c.in_image(c.project(p_C))) first_in_view_ns_ = tick.now_ns;
    }
    const double since_s = first_in_view_ns_ >= 0 ? ns_to_s(tick.now_ns - first_in_view_ns_) : -1.0;
    if (since_s >= blackout_.after_s && since_s < blackout_.after_s + blackout_.gap_s) {
      ++blacked_out_;
      return;
    }
  }
  if (faults_ != nullptr && !faults_->keep_frame(tick.now_ns)) return;
  // A full pool drops the frame (the detector holds every buffer; the pool counts it).
  if (render_into(ch_.frames, world_.camera, world_.scene, T_WC, frames_, tick.now_ns, frame_seq_)) {
    ++frames_;
    ++frame_seq_;
  }
}

}  // namespace swiftlet::sim
