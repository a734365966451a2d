// SPDX-License-Identifier: Apache-2.0
// What the 50 Hz mission task runs: a mission state machine turning the newest state estimate
// into the reference segment to follow now and the mode (DESIGN §3). One implementation per
// mission (hover_mission, gap_mission); the task and the graph see only this interface.
#pragma once
#include <array>
#include <limits>
#include <cstdint>
#include <span>

#include "core/msg/avoidance_status.hpp"
#include "core/msg/gap_sighting.hpp"
#include "core/msg/ground_command.hpp"
#include "core/msg/mission_status.hpp"
#include "core/msg/range_sample.hpp"
#include "core/msg/target_detection.hpp"
#include "core/msg/reference.hpp"
#include "core/msg/state_estimate.hpp"

namespace swiftlet::mission {

class SpeedGovernor;

class Mission {
 public:
  struct Output {
    msg::ReferenceSegment reference;
    msg::MissionMode mode = msg::MissionMode::Idle;
    bool mode_changed = false;
    bool done = false;
    // Missions that fold: the morphology to be in (arm angles, E.2), set on every step once the
    // mission commands the arms; the rate loop walks them there (control::MorphTransition).
    bool commands_arms = false;
    std::array<double, 4> arm_target_rad{};
  };
  // Everything a step sees, as one value: the newest estimate and what the mission's sensors
  // delivered since the last step, oldest first (landing: pad detections, rangefinder; dodge:
  // the avoidance's status updates; fold_gap: the gap seen by the forward camera).
  struct Inputs {
    const msg::StateEstimate& estimate;
    std::span<const msg::TargetDetection> detections = {};
    std::span<const msg::RangeSample> ranges = {};
    std::span<const msg::AvoidanceStatus> avoidance = {};
    std::span<const msg::GapSighting> gaps = {};
    // Onboard (CommandedMission): the ground station's commands, and the autopilot's newest state
    // (nullptr: no autopilot, as in sim).
    std::span<const msg::GroundCommand> commands = {};
    const msg::AutopilotStatus* autopilot = nullptr;
    // The executive saw a deadline storm since the last step (RuntimeBase::deadline_storms).
    bool deadline_storm = false;
  };
  virtual ~Mission() = default;
  virtual Output step(const Inputs& in, int64_t t_ns) = 0;
  // The latency-aware speed cap, for missions that fly one (nullptr: none), and the lowest cap
  // it set so far (+inf: none).
  virtual const SpeedGovernor* speed_governor() const { return nullptr; }
  virtual double lowest_speed_cap_mps() const { return std::numeric_limits<double>::infinity(); }
  // The answers to the ground commands of the last step (CommandedMission; others take none).
  virtual std::span<const msg::GroundCommandResult> command_results() const { return {}; }
};

}  // namespace swiftlet::mission
