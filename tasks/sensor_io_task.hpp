// SPDX-License-Identifier: Apache-2.0
// sensor_io, 1 kHz: drains the driver sources (IMU, pose) and fans each sample out to the
// channels of its consumers (one SPSC queue per consumer, DESIGN §3). Stamps wall_ns and
// trace_id at entry so latency is measured from here.
#pragma once
#include <vector>

#include "core/channel.hpp"
#include "core/publisher.hpp"
#include "core/recorder.hpp"
#include "core/task.hpp"
#include "core/msg/time.hpp"
#include "drivers/interfaces.hpp"

namespace swiftlet::tasks {

class SensorIoTask final : public Task {
 public:
  struct Outputs {
    std::vector<Channel<msg::ImuSample>*> imu;
    std::vector<Channel<msg::PoseMeasurement>*> pose;
    std::vector<Channel<msg::RangeSample>*> range;  // only with a RangeSource
  };
  SensorIoTask(drivers::ImuSource& imu, drivers::PoseSource& pose, Outputs out, drivers::RangeSource* range = nullptr)
      : imu_(imu), pose_(pose), range_(range), imu_out_(std::move(out.imu)), pose_out_(std::move(out.pose)),
        range_out_(std::move(out.range)) {}
  const TaskSpec& spec() const override { return spec_; }
  void step(const Tick& tick) override;
  void record_to(Recorder::Topic<msg::ImuSample>* imu, Recorder::Topic<msg::PoseMeasurement>* pose,
                 Recorder::Topic<msg::RangeSample>* range = nullptr) {
    imu_out_.record_to(imu);
    pose_out_.record_to(pose);
    range_out_.record_to(range);
  }

 private:
  TaskSpec spec_{.name = "sensor_io", .trigger = Periodic{kNsPerMs, 0}, .priority = 95};
  drivers::ImuSource& imu_;
  drivers::PoseSource& pose_;
  drivers::RangeSource* range_;
  Publisher<msg::ImuSample> imu_out_;
  Publisher<msg::PoseMeasurement> pose_out_;
  Publisher<msg::RangeSample> range_out_;
  uint64_t next_trace_id_ = 1;
  const uint16_t stage_imu_ = trace_name("imu_sample");
  const uint16_t stage_pose_ = trace_name("pose_sample");
};

}  // namespace swiftlet::tasks
