// SPDX-License-Identifier: Apache-2.0
// ekf, 250 Hz: propagates the vehicle error-state EKF with every queued IMU sample, then applies
// the (delayed) pose measurements that arrived (VIO-like sensor, gap PnP), re-propagating to the present (estimation::Ekf),
// and publishes the estimate to each consumer, with the health monitor's verdict on it
// (estimation::EstimatorHealthMonitor); after a rejection run it re-initializes the filter from
// the newest pose.
#pragma once
#include <vector>

#include "core/channel.hpp"
#include "core/publisher.hpp"
#include "core/histogram.hpp"
#include "core/recorder.hpp"
#include "core/task.hpp"
#include "tasks/flow_stages.hpp"
#include "core/msg/time.hpp"
#include "core/msg/mission_status.hpp"
#include "pipelines/estimation/ekf.hpp"
#include "pipelines/estimation/estimator_health.hpp"

namespace swiftlet::tasks {

class EkfTask final : public Task {
 public:
  struct Inputs {
    Channel<msg::ImuSample>& imu;
    Channel<msg::PoseMeasurement>& pose;
    Channel<msg::PoseMeasurement>* vision_pose = nullptr;  // gap detector (camera mode), optional
    // Camera-mode gap: the mission's mode. During GapApproach and GapTraverse the state comes
    // from the gap detections and the IMU only (A.3.1, A.5.4): the VIO-like poses (standing for
    // the down-looking sensors of A.2.6) are dropped, and counted.
    Channel<msg::MissionStatus>* mission_status = nullptr;
  };
  EkfTask(estimation::Ekf& ekf, const estimation::EstimatorHealthParams& health, Inputs in,
          std::vector<Channel<msg::StateEstimate>*> out, Histogram& imu_to_estimate_ns)
      : ekf_(ekf), health_(health), in_(in), out_(std::move(out)), latency_(imu_to_estimate_ns) {}
  const TaskSpec& spec() const override { return spec_; }
  void step(const Tick& tick) override;
  void record_to(Recorder::Topic<msg::StateEstimate>* topic) { out_.record_to(topic); }
  uint64_t vio_poses_dropped() const { return vio_dropped_; }
  const estimation::EstimatorHealthMonitor& health() const { return health_; }

 private:
  TaskSpec spec_{.name = "ekf", .trigger = Periodic{4 * kNsPerMs, 0}, .priority = 80};
  estimation::Ekf& ekf_;
  estimation::EstimatorHealthMonitor health_;
  Inputs in_;
  Publisher<msg::StateEstimate> out_;
  Histogram& latency_;
  const uint16_t stage_ekf_ = trace_name("ekf");
  const uint16_t stage_imu_absorbed_ = trace_name(kStageImuAbsorbed);
  const uint16_t stage_pose_fused_ = trace_name(kStagePoseFused);
  const uint16_t stage_pose_rejected_ = trace_name(kStagePoseRejected);
  const uint16_t counter_health_ = trace_name("estimator_health");
  msg::Header last_imu_;
  msg::MissionMode mode_ = msg::MissionMode::Idle;
  uint64_t vio_dropped_ = 0;
  msg::EstimatorHealth traced_health_ = msg::EstimatorHealth::Healthy;

  void fuse(const msg::PoseMeasurement& z, int64_t now_ns);
  void reinitialize_from(const msg::PoseMeasurement& z, int64_t now_ns);
};

}  // namespace swiftlet::tasks
