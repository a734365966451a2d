// SPDX-License-Identifier: Apache-2.0
#include "tasks/mission_task.hpp"

#include <algorithm>

#include <spdlog/spdlog.h>

#include "pipelines/mission/speed_governor.hpp"

namespace swiftlet::tasks {

void MissionTask::step(const Tick& tick) {
  estimate_in_.pop_latest(estimate_);
  size_t n_det = 0, n_range = 0, n_avoid = 0, n_gaps = 0, n_cmd = 0;
  if (sensors_.commands != nullptr) {
    while (n_cmd < kMaxPerStep && sensors_.commands->pop(commands_[n_cmd])) ++n_cmd;
  }
  if (sensors_.autopilot != nullptr && sensors_.autopilot->pop_latest(autopilot_)) has_autopilot_ = true;
  if (sensors_.detections != nullptr) {
    while (n_det < kMaxPerStep && sensors_.detections->pop(detections_[n_det])) ++n_det;
  }
  if (sensors_.range != nullptr) {
    while (n_range < kMaxPerStep && sensors_.range->pop(ranges_[n_range])) ++n_range;
  }
  if (sensors_.gaps != nullptr) {
    while (n_gaps < kMaxPerStep && sensors_.gaps->pop(gaps_[n_gaps])) ++n_gaps;
  }
  if (sensors_.avoidance != nullptr) {
    msg::AvoidanceStatus a;
    while (sensors_.avoidance->pop(a)) {
      if (n_avoid == kMaxPerStep) {  // keep the newest kMaxPerStep, in order
        std::move(avoidance_.begin() + 1, avoidance_.end(), avoidance_.begin());
        --n_avoid;
      }
      avoidance_[n_avoid++] = a;
    }
  }
  const uint64_t storms = storms_ != nullptr ? storms_->load(std::memory_order_relaxed) : 0;
  const bool storm = storms > storms_seen_;
  storms_seen_ = storms;
  mission::Mission::Output o;
  {
    // Planning on events (the gap's traverse through NLopt, A.6) allocates; each step's
    // allocations come from the step arena and are all freed by its end.
    const heap::ArenaScope step_memory(&arena_);
    o = mission_.step({.estimate = estimate_,
                                                    .detections = {detections_.data(), n_det},
                                                    .ranges = {ranges_.data(), n_range},
                                                    .avoidance = {avoidance_.data(), n_avoid},
                                                    .gaps = {gaps_.data(), n_gaps},
                                                    .commands = {commands_.data(), n_cmd},
                                                    .autopilot = has_autopilot_ ? &autopilot_ : nullptr,
                                                    .deadline_storm = storm},
                                                   tick.now_ns);
  }
  for (const msg::GroundCommandResult& r : mission_.command_results()) {
    spdlog::info("t={:.3f} s ground command {} {}", ns_to_s(tick.now_ns), r.command_id, r.accepted ? "accepted" : "refused");
    if (results_out_ != nullptr) results_out_->push(r);
  }
  if (const mission::SpeedGovernor* g = mission_.speed_governor()) {
    // The governor's input and output, as counter tracks beside the pipeline's flows.
    const mission::SpeedGovernor::State& st = g->state();
    trace_counter(counter_tau_, st.tau_s);
    trace_counter(counter_cap_, st.cap_mps);
    msg::SpeedGovernorStatus gs;
    gs.header.stamp_ns = tick.now_ns;
    gs.samples = st.samples;
    gs.latency_q_s = st.latency_q_s;
    gs.tau_s = st.tau_s;
    gs.v_bar_mps = st.v_bar_mps;
    gs.cap_mps = st.cap_mps;
    governor_out_.publish(tick.now_ns, gs);
  }
  if (o.mode_changed) spdlog::info("t={:.3f} s mission mode -> {}", ns_to_s(tick.now_ns), msg::to_string(o.mode));
  msg::ReferenceSegment ref = o.reference;
  msg::MissionStatus status;
  status.header.stamp_ns = tick.now_ns;
  status.mode = o.mode;
  status.done = o.done;
  reference_out_.publish(tick.now_ns, ref);
  status_out_.publish(tick.now_ns, status);
  if (o.commands_arms) {
    msg::ArmCommand arms;
    arms.header.stamp_ns = tick.now_ns;
    arms.theta_rad = o.arm_target_rad;
    arms_out_.publish(tick.now_ns, arms);
  }
}

}  // namespace swiftlet::tasks
