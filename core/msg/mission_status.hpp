// SPDX-License-Identifier: Apache-2.0
#pragma once
#include <cstdint>

#include "core/msg/header.hpp"

namespace swiftlet::msg {

// Modes of the mission state machine (DESIGN §3). Values are stable: they are recorded.
enum class MissionMode : uint8_t {
  Idle = 0, Takeoff, Hover, Explore, Track, Land, Landed, GapApproach, GapTraverse, Recover,
  Fold, Unfold, Failsafe,
  FlyToGoal,  // straight to a goal at a set speed (App. D's fly-to-goal scenario)
  Dodge,      // the avoidance overlay pre-empts the mode below it (DESIGN §3)
  kLast = Dodge,
};

inline const char* to_string(MissionMode m) {
  switch (m) {
    case MissionMode::Idle: return "Idle";
    case MissionMode::Takeoff: return "Takeoff";
    case MissionMode::Hover: return "Hover";
    case MissionMode::Explore: return "Explore";
    case MissionMode::Track: return "Track";
    case MissionMode::Land: return "Land";
    case MissionMode::Landed: return "Landed";
    case MissionMode::GapApproach: return "GapApproach";
    case MissionMode::GapTraverse: return "GapTraverse";
    case MissionMode::Recover: return "Recover";
    case MissionMode::Fold: return "Fold";
    case MissionMode::Unfold: return "Unfold";
    case MissionMode::Failsafe: return "Failsafe";
    case MissionMode::FlyToGoal: return "FlyToGoal";
    case MissionMode::Dodge: return "Dodge";
  }
  return "?";
}

struct MissionStatus {
  Header header;
  MissionMode mode = MissionMode::Idle;
  bool done = false;
};

}  // namespace swiftlet::msg
