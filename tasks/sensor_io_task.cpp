// SPDX-License-Identifier: Apache-2.0
#include "tasks/sensor_io_task.hpp"

#include "core/clock.hpp"

namespace swiftlet::tasks {

void SensorIoTask::step(const Tick& tick) {
  msg::ImuSample imu;
  while (imu_.read(imu)) {
    imu.header.trace_id = next_trace_id_++;
    imu.header.wall_ns = latency_clock_now_ns();
    trace_stage(stage_imu_, imu.header.trace_id);
    imu_out_.forward(tick.now_ns, imu);
  }
  msg::PoseMeasurement pose;
  while (pose_.read(pose)) {
    pose.header.trace_id = next_trace_id_++;
    pose.header.wall_ns = latency_clock_now_ns();
    trace_stage(stage_pose_, pose.header.trace_id);
    pose_out_.forward(tick.now_ns, pose);
  }
  if (range_ != nullptr) {
    msg::RangeSample r;
    while (range_->read(r)) {
      range_out_.forward(tick.now_ns, r);
    }
  }
}

}  // namespace swiftlet::tasks
