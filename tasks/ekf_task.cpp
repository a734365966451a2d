// SPDX-License-Identifier: Apache-2.0
#include "tasks/ekf_task.hpp"

#include <algorithm>

#include "core/clock.hpp"

namespace swiftlet::tasks {

void EkfTask::fuse(const msg::PoseMeasurement& z, int64_t now_ns) {
  const estimation::UpdateStatus status = ekf_.update_pose(z);
  const bool applied = status == estimation::UpdateStatus::Applied;
  trace_stage(applied ? stage_pose_fused_ : stage_pose_rejected_, z.header.trace_id);
  if (health_.on_update(status, now_ns)) reinitialize_from(z, now_ns);
}

// The filter and its pose source disagree for good: start over from the pose, carried forward
// from its capture to the newest IMU sample on the current velocity (the samples in between are
// already absorbed), keeping the velocity and the biases, which the IMU still observes.
void EkfTask::reinitialize_from(const msg::PoseMeasurement& z, int64_t now_ns) {
  msg::StateEstimate x0 = ekf_.estimate();
  const int64_t newest_ns = std::max(last_imu_.stamp_ns, z.header.stamp_ns);
  x0.p_WB = z.p_WB + x0.v_WB * ns_to_s(newest_ns - z.header.stamp_ns);
  if (z.has_attitude) x0.q_WB = z.q_WB;
  ekf_.reset(x0, newest_ns);
  health_.on_reinitialized(now_ns);
}

void EkfTask::step(const Tick& tick) {
  msg::ImuSample imu;
  bool fresh = false;
  while (in_.imu.pop(imu)) {
    // Only the newest sample's id continues into the estimate; the others' flows end here.
    if (fresh) trace_stage(stage_imu_absorbed_, last_imu_.trace_id);
    fresh = true;
    ekf_.propagate(imu);
    last_imu_ = imu.header;
  }
  msg::MissionStatus status;
  while (in_.mission_status != nullptr && in_.mission_status->pop(status)) mode_ = status.mode;
  const bool vision_only =
      in_.mission_status != nullptr && (mode_ == msg::MissionMode::GapApproach || mode_ == msg::MissionMode::GapTraverse);
  msg::PoseMeasurement z;
  while (in_.pose.pop(z)) {
    if (vision_only) {
      ++vio_dropped_;
      trace_stage(stage_pose_rejected_, z.header.trace_id);
      continue;
    }
    fuse(z, tick.now_ns);
  }
  while (in_.vision_pose != nullptr && in_.vision_pose->pop(z)) fuse(z, tick.now_ns);
  if (fresh) trace_stage(stage_ekf_, last_imu_.trace_id);
  msg::StateEstimate x = ekf_.estimate();
  x.header.stamp_ns = ekf_.initialized() ? x.header.stamp_ns : tick.now_ns;
  x.health = health_.assess(x, tick.now_ns);
  if (x.health != traced_health_) {
    traced_health_ = x.health;
    trace_counter(counter_health_, static_cast<double>(x.health));
  }
  continue_trace(x.header, last_imu_);
  out_.publish(tick.now_ns, x);
  if (fresh) record_latency(latency_, last_imu_);
}

}  // namespace swiftlet::tasks
