// SPDX-License-Identifier: Apache-2.0
// What the 50 Hz mission task runs: a mission state machine turning the newest state estimate
// into the reference segment to follow now and the mode (DESIGN §3). One implementation per
// mission (hover_mission, gap_mission); the task and the graph see only this interface.
#pragma once
#include <cstdint>

#include "core/msg/mission_status.hpp"
#include "core/msg/range_sample.hpp"
#include "core/msg/target_detection.hpp"
#include "core/msg/reference.hpp"
#include "core/msg/state_estimate.hpp"

namespace swiftlet::mission {

class Mission {
 public:
  struct Output {
    msg::ReferenceSegment reference;
    msg::MissionMode mode = msg::MissionMode::Idle;
    bool mode_changed = false;
    bool done = false;
  };
  virtual ~Mission() = default;
  virtual Output step(const msg::StateEstimate& x, int64_t t_ns) = 0;
  // Sensor inputs some missions use (landing); the task forwards them before each step.
  virtual void on_detection(const msg::TargetDetection& /*detection*/) {}
  virtual void on_range(const msg::RangeSample& /*range*/) {}
};

}  // namespace swiftlet::mission
