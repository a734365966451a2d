// SPDX-License-Identifier: Apache-2.0
#include "tasks/avoidance_task.hpp"

#include <stdexcept>

#include "core/msg/reference_sampling.hpp"
#include "pipelines/perception/event/obstacle_geometry.hpp"

namespace swiftlet::tasks {

AvoidanceTask::AvoidanceTask(const planning::ObstacleAvoidanceParams& params,
                             const control::PositionControllerParams& controller,
                             std::span<const msg::CameraDescription> cameras, Inputs in, Outputs out,
                             Histogram& events_to_command_ns)
    : avoidance_(params), controller_(controller), in_(in), command_out_({&out.command}),
      status_out_(std::move(out.status)), latency_(events_to_command_ns) {
  if (cameras.empty() || cameras.size() > T_BC_.size()) throw std::runtime_error("avoidance: 1 or 2 cameras");
  for (size_t i = 0; i < T_BC_.size(); ++i) T_BC_[i] = cameras[std::min(i, cameras.size() - 1)].T_BC();
  // The velocity controller: the position controller with zero position error and its own gain.
  controller_.k_v = Eigen::Vector3d::Constant(params.velocity_gain_per_s);
  controller_.k_tilt = params.tilt_gain_per_s;
  controller_.max_tilt_rad = params.max_tilt_rad;
  controller_.max_rate_radps = params.max_rate_radps;
  in_.detections.set_wakeup(&wakeup());
}

void AvoidanceTask::step(const Tick& tick) {
  msg::StateEstimate e;
  while (in_.estimate.pop(e)) {
    history_.push(e);
    estimate_ = e;
  }
  in_.reference.pop_latest(reference_);
  bool any = false;
  msg::Header cause;
  std::array<planning::ObstacleInW, msg::ObstacleDetection::kMaxObstacles> located;
  while (in_.detections.pop(detection_)) {
    ++stats_.detections;
    any = true;
    cause = detection_.header;
    trace_stage(stage_avoidance_, cause.trace_id);
    const msg::StateEstimate* x = history_.at(detection_.header.stamp_ns, kMaxEstimateAge);
    if (x == nullptr) {
      ++stats_.no_estimate;
      continue;
    }
    Eigen::Isometry3d T_WB = Eigen::Isometry3d::Identity();
    T_WB.linear() = x->q_WB.toRotationMatrix();
    T_WB.translation() = x->p_WB;
    const Eigen::Isometry3d& T_BC = T_BC_[std::min<size_t>(detection_.camera, T_BC_.size() - 1)];
    size_t n = 0;
    for (uint32_t k = 0; k < detection_.count && k < located.size(); ++k) {
      const msg::ObstacleObservation& o = detection_.obstacles[k];
      if (o.depth_source == msg::ObstacleDepthSource::None) continue;
      perception::obstacle_points_W(o, T_WB, T_BC, located[n].p_W, located[n].points_W);
      ++n;
    }
    stats_.obstacles += n;
    avoidance_.add_detection(detection_.header.stamp_ns, {located.data(), n});
  }
  if (!any) return;

  const msg::ReferenceState ref = msg::sample(reference_, tick.now_ns);
  const planning::AvoidanceOutput out = avoidance_.step({.t_ns = tick.now_ns,
                                                         .p_WB = estimate_.p_WB,
                                                         .v_WB = estimate_.v_WB,
                                                         .heading_W = estimate_.q_WB * Eigen::Vector3d::UnitX(),
                                                         .p_ref_W = ref.p_W,
                                                         .v_ref_W = ref.v_W});
  const bool fly = out.active && reference_.armed && estimate_.valid;
  if (fly && !was_active_) ++stats_.activations;
  was_active_ = fly;
  msg::AvoidanceStatus status;
  status.header.stamp_ns = tick.now_ns;
  continue_trace(status.header, cause);
  status.active = fly;
  status.tracks = static_cast<uint8_t>(out.tracks);
  status.min_eta_m = out.min_eta_m;
  status.max_force_mps = out.max_force_mps;
  status.v_cmd_W = out.v_cmd_W;
  status.perception_latency_ns = tick.now_ns - cause.stamp_ns;
  status_out_.publish(tick.now_ns, status);
  if (!fly) return;
  // Velocity control (D.26): the set-point is where the vehicle is, moving at v_cmd.
  msg::ReferenceState v_ref;
  v_ref.p_W = estimate_.p_WB;
  v_ref.v_W = out.v_cmd_W;
  v_ref.yaw_rad = ref.yaw_rad;
  msg::RateThrustCommand cmd = control::position_control(estimate_, v_ref, controller_);
  cmd.header.stamp_ns = tick.now_ns;
  continue_trace(cmd.header, cause);
  command_out_.publish(tick.now_ns, cmd);
  ++stats_.commands;
  record_latency(latency_, cause);
}

}  // namespace swiftlet::tasks
