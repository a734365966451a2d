// SPDX-License-Identifier: Apache-2.0
// mission, 50 Hz: the state machine of the configured mission (mission::Mission) on the newest
// estimate; publishes the reference segment to follow and the mode. Transitions are logged.
// Optional inputs (landing): target detections and rangefinder samples, all forwarded in order
// to the mission before its step.
#pragma once
#include <vector>

#include "core/channel.hpp"
#include "core/recorder.hpp"
#include "core/msg/mission_status.hpp"
#include "core/msg/range_sample.hpp"
#include "core/msg/reference.hpp"
#include "core/msg/target_detection.hpp"
#include "core/msg/state_estimate.hpp"
#include "core/task.hpp"
#include "core/msg/time.hpp"
#include "pipelines/mission/mission.hpp"

namespace swiftlet::tasks {

class MissionTask final : public Task {
 public:
  struct Outputs {
    std::vector<Channel<msg::ReferenceSegment>*> reference;
    std::vector<Channel<msg::MissionStatus>*> status;
  };
  struct SensorInputs {
    Channel<msg::TargetDetection>* detections = nullptr;
    Channel<msg::RangeSample>* range = nullptr;
  };
  MissionTask(mission::Mission& mission, Channel<msg::StateEstimate>& estimate, Outputs out)
      : mission_(mission), estimate_in_(estimate), out_(std::move(out)) {}
  MissionTask(mission::Mission& mission, Channel<msg::StateEstimate>& estimate, Outputs out, SensorInputs sensors)
      : mission_(mission), estimate_in_(estimate), out_(std::move(out)), sensors_(sensors) {}
  const TaskSpec& spec() const override { return spec_; }
  void step(const Tick& tick) override;
  void record_to(Recorder::Topic<msg::ReferenceSegment>* reference, Recorder::Topic<msg::MissionStatus>* status) {
    rec_reference_ = reference;
    rec_status_ = status;
  }

 private:
  TaskSpec spec_{"mission", Periodic{20 * kNsPerMs, 0}, 50, -1, 0};
  mission::Mission& mission_;
  Channel<msg::StateEstimate>& estimate_in_;
  Outputs out_;
  SensorInputs sensors_;
  msg::StateEstimate estimate_;
  uint64_t seq_ = 0;
  Recorder::Topic<msg::ReferenceSegment>* rec_reference_ = nullptr;
  Recorder::Topic<msg::MissionStatus>* rec_status_ = nullptr;
};

}  // namespace swiftlet::tasks
