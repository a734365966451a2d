// SPDX-License-Identifier: Apache-2.0
// The output side shared by the two tasks that can fill the 100 Hz controller slot (controller,
// mpc): stamp a rate/thrust command with the estimate's trace, publish it to the rate loop,
// record it, and measure imu→command latency on fresh estimates.
#pragma once
#include "core/channel.hpp"
#include "core/clock.hpp"
#include "core/histogram.hpp"
#include "core/msg/commands.hpp"
#include "core/recorder.hpp"
#include "core/task.hpp"

namespace swiftlet::tasks {

class RateCommandOutput {
 public:
  RateCommandOutput(Channel<msg::RateThrustCommand>& out, Histogram& imu_to_command_ns)
      : out_(out), latency_(imu_to_command_ns) {}
  void record_to(Recorder::Topic<msg::RateThrustCommand>* topic) { rec_ = topic; }

  void publish(const Tick& tick, msg::RateThrustCommand cmd, const msg::Header& estimate, bool fresh_estimate) {
    cmd.header.stamp_ns = tick.now_ns;
    cmd.header.seq = seq_++;
    cmd.header.trace_id = estimate.trace_id;
    cmd.header.wall_ns = estimate.wall_ns;
    out_.push(cmd);
    if (fresh_estimate && estimate.wall_ns > 0) latency_.record(monotonic_now_ns() - estimate.wall_ns);
    if (rec_ != nullptr) rec_->push(tick.now_ns, cmd);
  }

 private:
  Channel<msg::RateThrustCommand>& out_;
  Histogram& latency_;
  Recorder::Topic<msg::RateThrustCommand>* rec_ = nullptr;
  uint64_t seq_ = 0;
};

}  // namespace swiftlet::tasks
