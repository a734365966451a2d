// SPDX-License-Identifier: Apache-2.0
// replay_source, 1 kHz, top priority (the plant's slot): releases recorded sensor messages into
// the sensor channels at the tick they entered the recorded flight graph (their log time), so
// the flight graph sees exactly the inputs, in the same ticks and order, as when recorded.
#pragma once
#include <vector>

#include "core/channel.hpp"
#include "core/recorder.hpp"
#include "core/task.hpp"
#include "core/msg/time.hpp"

namespace swiftlet::tasks {

class ReplaySourceTask final : public Task {
 public:
  ReplaySourceTask(std::vector<Recorded<msg::ImuSample>> imu, std::vector<Recorded<msg::PoseMeasurement>> pose,
                   Channel<msg::ImuSample>& imu_out, Channel<msg::PoseMeasurement>& pose_out)
      : imu_(std::move(imu)), pose_(std::move(pose)), imu_out_(imu_out), pose_out_(pose_out) {}
  const TaskSpec& spec() const override { return spec_; }
  void step(const Tick& tick) override {
    for (; next_imu_ < imu_.size() && imu_[next_imu_].log_time_ns <= tick.now_ns; ++next_imu_) {
      imu_out_.push(imu_[next_imu_].msg);
    }
    for (; next_pose_ < pose_.size() && pose_[next_pose_].log_time_ns <= tick.now_ns; ++next_pose_) {
      pose_out_.push(pose_[next_pose_].msg);
    }
  }
  bool exhausted() const { return next_imu_ >= imu_.size() && next_pose_ >= pose_.size(); }

 private:
  TaskSpec spec_{"replay_source", Periodic{kNsPerMs, 0}, 99, -1, 0};
  std::vector<Recorded<msg::ImuSample>> imu_;
  std::vector<Recorded<msg::PoseMeasurement>> pose_;
  Channel<msg::ImuSample>& imu_out_;
  Channel<msg::PoseMeasurement>& pose_out_;
  size_t next_imu_ = 0;
  size_t next_pose_ = 0;
};

}  // namespace swiftlet::tasks
