// SPDX-License-Identifier: Apache-2.0
// ekf, 250 Hz: propagates the vehicle error-state EKF with every queued IMU sample, then applies
// the (delayed) pose measurements that arrived, re-propagating to the present (estimation::Ekf),
// and publishes the estimate to each consumer.
#pragma once
#include <vector>

#include "core/channel.hpp"
#include "core/histogram.hpp"
#include "core/recorder.hpp"
#include "core/task.hpp"
#include "core/time.hpp"
#include "pipelines/estimation/ekf.hpp"

namespace swiftlet::tasks {

class EkfTask final : public Task {
 public:
  struct Inputs {
    Channel<msg::ImuSample>& imu;
    Channel<msg::PoseMeasurement>& pose;
  };
  EkfTask(estimation::Ekf& ekf, Inputs in, std::vector<Channel<msg::StateEstimate>*> out, Histogram& imu_to_estimate_ns)
      : ekf_(ekf), in_(in), out_(std::move(out)), latency_(imu_to_estimate_ns) {}
  const TaskSpec& spec() const override { return spec_; }
  void step(const Tick& tick) override;
  void record_to(Recorder::Topic<msg::StateEstimate>* topic) { rec_ = topic; }

 private:
  TaskSpec spec_{"ekf", Periodic{4 * kNsPerMs, 0}, 80, -1, 0};
  estimation::Ekf& ekf_;
  Inputs in_;
  std::vector<Channel<msg::StateEstimate>*> out_;
  Histogram& latency_;
  const uint16_t stage_ekf_ = trace_name("ekf");
  uint64_t seq_ = 0;
  msg::Header last_imu_;
  Recorder::Topic<msg::StateEstimate>* rec_ = nullptr;
};

}  // namespace swiftlet::tasks
