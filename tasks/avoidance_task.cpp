// SPDX-License-Identifier: Apache-2.0
#include "tasks/avoidance_task.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/msg/gravity.hpp"
#include "core/msg/reference_sampling.hpp"
#include "pipelines/perception/event/obstacle_geometry.hpp"

namespace swiftlet::tasks {

AvoidanceTask::AvoidanceTask(const planning::ObstacleAvoidanceParams& params,
                             const control::PositionControllerParams& controller,
                             std::span<const msg::CameraDescription> cameras, Inputs in, Outputs out,
                             Histogram& events_to_command_ns, Delay delay)
    : avoidance_(params), controller_(controller), in_(in), command_out_({&out.command}),
      status_out_(std::move(out.status)), latency_(events_to_command_ns), delay_(delay),
      held_(delay.added_ns, delay.added_ns > 0 ? kMaxHeld : 1) {
  if (cameras.empty() || cameras.size() > T_BC_.size()) throw std::runtime_error("avoidance: 1 or 2 cameras");
  for (size_t i = 0; i < T_BC_.size(); ++i) T_BC_[i] = cameras[std::min(i, cameras.size() - 1)].T_BC();
  // The velocity controller: the position controller with zero position error and its own gain.
  controller_.k_v = Eigen::Vector3d::Constant(params.velocity_gain_per_s);
  controller_.k_tilt = params.tilt_gain_per_s;
  controller_.max_tilt_rad = params.max_tilt_rad;
  controller_.max_rate_radps = params.max_rate_radps;
  // evade: the side-step's ū is the bound of (C.5) on the lateral input, so the tilt that holds
  // the height while accelerating sideways at ū, atan(ū/g), bounds the controller's.
  if (params.method == planning::ObstacleAvoidanceParams::Method::Evade) {
    controller_.max_tilt_rad =
        std::min(controller_.max_tilt_rad, std::atan(avoidance_.params().evade.accel_mps2 / kGravity_mps2));
  }
  in_.detections.set_wakeup(&wakeup());
}

void AvoidanceTask::step(const Tick& tick) {
  msg::StateEstimate e;
  while (in_.estimate.pop(e)) {
    history_.push(e);
    estimate_ = e;
  }
  in_.reference.pop_latest(reference_);
  // Detections are located with the estimate at their stamp as they arrive; with an injected
  // latency the located obstacles wait in the delay line (the stamp stays: the tracker predicts
  // them to now, and the governor sees the whole latency).
  bool any = false;
  msg::Header cause;
  const bool delaying = delay_.added_ns > 0 && tick.now_ns >= delay_.from_ns;
  while (in_.detections.pop(detection_)) {
    ++stats_.detections;
    trace_stage(stage_avoidance_, detection_.header.trace_id);
    const bool located = locate(detection_, located_);
    if (delaying) {
      if (located) held_.push(located_);
      continue;
    }
    any = true;
    cause = detection_.header;
    if (located) avoidance_.add_detection(located_.header.stamp_ns, {located_.obstacles.data(), located_.count});
  }
  while (held_.pop_due(tick.now_ns, located_)) {
    any = true;
    cause = located_.header;
    avoidance_.add_detection(located_.header.stamp_ns, {located_.obstacles.data(), located_.count});
  }
  stats_.delayed = held_.pushed();
  stats_.delay_dropped = held_.dropped();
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
  if (out.evasion_started) ++stats_.evasions;
  // Velocity control (D.26): the set-point is where the vehicle is, moving at v_cmd; evade: the
  // side-step's own reference, its acceleration fed forward.
  msg::ReferenceState fly_ref = out.reference;
  if (!out.has_reference) {
    fly_ref = msg::ReferenceState{};
    fly_ref.p_W = estimate_.p_WB;
    fly_ref.v_W = out.v_cmd_W;
  }
  fly_ref.yaw_rad = ref.yaw_rad;
  msg::RateThrustCommand cmd = control::position_control(estimate_, fly_ref, controller_);
  cmd.header.stamp_ns = tick.now_ns;
  continue_trace(cmd.header, cause);
  command_out_.publish(tick.now_ns, cmd);
  ++stats_.commands;
  record_latency(latency_, cause);
}

bool AvoidanceTask::locate(const msg::ObstacleDetection& d, Located& out) {
  const msg::StateEstimate* x = history_.at(d.header.stamp_ns, kMaxEstimateAge);
  if (x == nullptr) {
    ++stats_.no_estimate;
    return false;
  }
  Eigen::Isometry3d T_WB = Eigen::Isometry3d::Identity();
  T_WB.linear() = x->q_WB.toRotationMatrix();
  T_WB.translation() = x->p_WB;
  const Eigen::Isometry3d& T_BC = T_BC_[std::min<size_t>(d.camera, T_BC_.size() - 1)];
  out.header = d.header;
  out.count = 0;
  for (uint32_t k = 0; k < d.count && out.count < out.obstacles.size(); ++k) {
    const msg::ObstacleObservation& o = d.obstacles[k];
    if (o.depth_source == msg::ObstacleDepthSource::None) continue;
    planning::ObstacleInW& w = out.obstacles[out.count++];
    perception::obstacle_points_W(o, T_WB, T_BC, w.p_W, w.points_W);
  }
  stats_.obstacles += out.count;
  return true;
}

}  // namespace swiftlet::tasks
