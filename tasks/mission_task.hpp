// SPDX-License-Identifier: Apache-2.0
// mission, 50 Hz: the state machine of the configured mission (mission::Mission) on the newest
// estimate; publishes the reference segment to follow and the mode. Transitions are logged.
// Optional inputs (landing: target detections and rangefinder samples; dodge: the avoidance's
// status; fold_gap: gap sightings), all handed in order to the mission's step. The mission steps
// inside a step arena (core/heap.hpp): what a planning step allocates never reaches the heap.
#pragma once
#include <array>
#include <atomic>
#include <vector>

#include "core/channel.hpp"
#include "core/heap.hpp"
#include "core/publisher.hpp"
#include "core/recorder.hpp"
#include "core/msg/commands.hpp"
#include "core/msg/ground_command.hpp"
#include "core/msg/mission_status.hpp"
#include "core/msg/speed_governor_status.hpp"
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
    std::vector<Channel<msg::ArmCommand>*> arms = {};  // missions that fold: their arm targets
    Channel<msg::GroundCommandResult>* command_results = nullptr;  // onboard: answers to the ground
  };
  struct SensorInputs {
    Channel<msg::TargetDetection>* detections = nullptr;
    Channel<msg::RangeSample>* range = nullptr;
    Channel<msg::AvoidanceStatus>* avoidance = nullptr;
    Channel<msg::GapSighting>* gaps = nullptr;
    Channel<msg::GroundCommand>* commands = nullptr;         // onboard: the ground station's
    Channel<msg::AutopilotStatus>* autopilot = nullptr;      // onboard: PX4's state
  };
  MissionTask(mission::Mission& mission, Channel<msg::StateEstimate>& estimate, Outputs out, SensorInputs sensors)
      : mission_(mission), estimate_in_(estimate), reference_out_(std::move(out.reference)),
        status_out_(std::move(out.status)), arms_out_(std::move(out.arms)), results_out_(out.command_results),
        sensors_(sensors) {}
  const TaskSpec& spec() const override { return spec_; }
  void step(const Tick& tick) override;
  void record_to(Recorder::Topic<msg::ReferenceSegment>* reference, Recorder::Topic<msg::MissionStatus>* status) {
    reference_out_.record_to(reference);
    status_out_.record_to(status);
  }
  void record_arms_to(Recorder::Topic<msg::ArmCommand>* arms) { arms_out_.record_to(arms); }
  const heap::Arena& arena() const { return arena_; }
  // The runtime's deadline-storm count (RuntimeBase::deadline_storms): a rise is handed to the
  // mission (its failsafe hovers and lands). nullptr: not watched.
  void watch_deadline_storms(const std::atomic<uint64_t>* storms) { storms_ = storms; }
  // The speed governor's state each step (missions that have one).
  void record_governor_to(Recorder::Topic<msg::SpeedGovernorStatus>* governor) { governor_out_.record_to(governor); }

 private:
  TaskSpec spec_{.name = "mission", .trigger = Periodic{20 * kNsPerMs, 0}, .priority = 50};
  mission::Mission& mission_;
  Channel<msg::StateEstimate>& estimate_in_;
  Publisher<msg::ReferenceSegment> reference_out_;
  Publisher<msg::MissionStatus> status_out_;
  Publisher<msg::ArmCommand> arms_out_;
  Publisher<msg::SpeedGovernorStatus> governor_out_;  // recorded only
  Channel<msg::GroundCommandResult>* results_out_;
  msg::AutopilotStatus autopilot_;
  bool has_autopilot_ = false;
  SensorInputs sensors_;
  const std::atomic<uint64_t>* storms_ = nullptr;
  // NLopt's SLSQP on the traverse's two variables needs a few kB; the summary reports the peak.
  heap::Arena arena_{"mission", 4u << 20};
  uint64_t storms_seen_ = 0;
  const uint16_t counter_tau_ = trace_name("governor_tau_s");
  const uint16_t counter_cap_ = trace_name("governor_cap_mps");
  msg::StateEstimate estimate_;
  // What arrived since the last step, handed to the mission as one Inputs value (no allocation:
  // the channels feeding them hold at most this many).
  static constexpr size_t kMaxPerStep = 32;
  std::array<msg::TargetDetection, kMaxPerStep> detections_;
  std::array<msg::RangeSample, kMaxPerStep> ranges_;
  std::array<msg::GapSighting, kMaxPerStep> gaps_;
  std::array<msg::GroundCommand, kMaxPerStep> commands_;
  // The avoidance reports ~1 kHz: only the newest few matter; older ones are drained unseen.
  std::array<msg::AvoidanceStatus, kMaxPerStep> avoidance_;
};

}  // namespace swiftlet::tasks
