// SPDX-License-Identifier: Apache-2.0
#include "tasks/controller_task.hpp"

#include "core/clock.hpp"
#include "core/msg/reference_sampling.hpp"

namespace swiftlet::tasks {

void ControllerTask::step(const Tick& tick) {
  const bool fresh = in_.estimate.pop_latest(estimate_);
  in_.reference.pop_latest(reference_);
  if (fresh) trace_stage(stage_controller_, estimate_.header.trace_id);
  msg::RateThrustCommand cmd;
  if (reference_.armed && estimate_.valid) {
    cmd = control::position_control(estimate_, msg::sample(reference_, tick.now_ns), params_);
  }
  cmd.header.stamp_ns = tick.now_ns;
  cmd.header.seq = seq_++;
  cmd.header.trace_id = estimate_.header.trace_id;
  cmd.header.wall_ns = estimate_.header.wall_ns;
  out_.push(cmd);
  if (fresh && estimate_.header.wall_ns > 0) latency_.record(monotonic_now_ns() - estimate_.header.wall_ns);
  if (rec_ != nullptr) rec_->push(tick.now_ns, cmd);
}

}  // namespace swiftlet::tasks
