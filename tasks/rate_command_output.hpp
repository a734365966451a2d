// SPDX-License-Identifier: Apache-2.0
// The output side shared by the two tasks that can fill the 100 Hz controller slot (controller,
// mpc): stamp a rate/thrust command with the estimate's trace, publish it to the rate loop,
// record it, and measure imu→command latency on fresh estimates.
#pragma once
#include "core/channel.hpp"
#include "core/publisher.hpp"
#include "core/clock.hpp"
#include "core/histogram.hpp"
#include "core/msg/commands.hpp"
#include "core/recorder.hpp"
#include "core/task.hpp"

namespace swiftlet::tasks {

class RateCommandOutput {
 public:
  RateCommandOutput(Channel<msg::RateThrustCommand>& out, Histogram& imu_to_command_ns)
      : out_({&out}), latency_(imu_to_command_ns) {}
  void record_to(Recorder::Topic<msg::RateThrustCommand>* topic) { out_.record_to(topic); }

  void publish(const Tick& tick, msg::RateThrustCommand cmd, const msg::Header& estimate, bool fresh_estimate) {
    cmd.header.stamp_ns = tick.now_ns;
    continue_trace(cmd.header, estimate);
    out_.publish(tick.now_ns, cmd);
    if (fresh_estimate) record_latency(latency_, estimate);
  }

 private:
  Publisher<msg::RateThrustCommand> out_;
  Histogram& latency_;
};

}  // namespace swiftlet::tasks
