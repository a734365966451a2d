// SPDX-License-Identifier: Apache-2.0
// The dodge mission's state machine (App. D.2.2) driven by an ideal vehicle that follows the
// reference exactly: hover and fly-to-goal phases, and the Dodge overlay — on while the avoidance
// reports it, back to the mode below afterwards, and the reference below it left untouched.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "core/msg/reference_sampling.hpp"
#include "core/msg/time.hpp"
#include "pipelines/mission/dodge_mission.hpp"

namespace swiftlet::mission {
namespace {

using msg::MissionMode;

struct Flight {
  std::vector<MissionMode> modes{MissionMode::Idle};
  std::vector<int64_t> mode_changes;  // stamps of steps reporting mode_changed
  double max_speed_mps = 0.0;
  Eigen::Vector3d end_W = Eigen::Vector3d::Zero();
  bool done = false;
};

constexpr int64_t kStep = 20 * kNsPerMs;

// 50 Hz steps; `dodging(t)` is what the avoidance reports at t.
template <class F>
Flight fly(DodgeMission& m, int64_t t_max_ns, F dodging) {
  Flight f;
  msg::StateEstimate x;
  x.valid = true;
  for (int64_t t = 0; t < t_max_ns && !f.done; t += kStep) {
    msg::AvoidanceStatus a;
    a.active = dodging(t);
    const auto out = m.step({.estimate = x, .avoidance = std::span(&a, 1)}, t);
    if (out.mode != f.modes.back()) f.modes.push_back(out.mode);
    if (out.mode_changed) f.mode_changes.push_back(t);
    f.done = out.done;
    if (out.reference.armed) {
      const msg::ReferenceState r = msg::sample(out.reference, t + kStep);
      x.p_WB = r.p_W;
      x.v_WB = r.v_W;
      f.max_speed_mps = std::max(f.max_speed_mps, r.v_W.norm());
    }
  }
  f.end_W = x.p_WB;
  return f;
}

TEST(DodgeMission, HoverScenarioHoldsThenFinishesInTheAir) {
  DodgeMissionParams p;
  DodgeMission m(p);
  const Flight f = fly(m, s_to_ns(30), [](int64_t) { return false; });
  EXPECT_EQ(f.modes, (std::vector<MissionMode>{MissionMode::Idle, MissionMode::Takeoff, MissionMode::Hover}));
  EXPECT_TRUE(f.done);
  EXPECT_NEAR(f.end_W.z(), p.takeoff_height_m, 1e-6);
  // Take-off and settle are changes; the settle hover turning into the scenario's hold is not.
  EXPECT_EQ(f.mode_changes.size(), 2u);
}

TEST(DodgeMission, FlyToGoalCruisesAtItsSpeedToTheGoal) {
  DodgeMissionParams p;
  p.scenario = DodgeMissionParams::Scenario::FlyToGoal;
  DodgeMission m(p);
  const Flight f = fly(m, s_to_ns(30), [](int64_t) { return false; });
  EXPECT_EQ(f.modes, (std::vector<MissionMode>{MissionMode::Idle, MissionMode::Takeoff, MissionMode::Hover,
                                                MissionMode::FlyToGoal, MissionMode::Hover}));
  EXPECT_TRUE(f.done);
  EXPECT_NEAR((f.end_W - (m.hover_point_W() + p.goal_offset_m)).norm(), 0.0, 1e-3);
  EXPECT_NEAR(f.max_speed_mps, p.speed_mps, 0.05);  // the take-off's min-jerk peak is 1.875 · 1.5/2 m/s
}

TEST(DodgeMission, TheOverlayPreemptsTheModeAndHandsBack) {
  DodgeMissionParams p;
  p.scenario = DodgeMissionParams::Scenario::FlyToGoal;
  DodgeMission with(p), without(p);
  const int64_t on = s_to_ns(6.0), off = s_to_ns(6.5);  // during the cruise
  const auto dodging = [&](int64_t t) { return t >= on && t < off; };
  const Flight f = fly(with, s_to_ns(30), dodging);
  EXPECT_EQ(f.modes, (std::vector<MissionMode>{MissionMode::Idle, MissionMode::Takeoff, MissionMode::Hover,
                                                MissionMode::FlyToGoal, MissionMode::Dodge, MissionMode::FlyToGoal,
                                                MissionMode::Hover}));
  EXPECT_NE(std::find(f.mode_changes.begin(), f.mode_changes.end(), on), f.mode_changes.end());
  EXPECT_NE(std::find(f.mode_changes.begin(), f.mode_changes.end(), off), f.mode_changes.end());
  // The phase below ran on: the same references and the same end as without the overlay.
  const Flight g = fly(without, s_to_ns(30), [](int64_t) { return false; });
  EXPECT_EQ(f.end_W, g.end_W);
  EXPECT_EQ(f.max_speed_mps, g.max_speed_mps);
}

TEST(DodgeMissionParams, AGoalCloserThanTheRampsIsAnError) {
  DodgeMissionParams p;
  p.scenario = DodgeMissionParams::Scenario::FlyToGoal;
  p.goal_offset_m = Eigen::Vector3d(0.3, 0, 0);
  std::vector<std::string> errors;
  auto report = [&](const char* key, const std::string& what) { errors.push_back(std::string(key) + ": " + what); };
  p.valid(report);
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_NE(errors[0].find("goal_offset_m"), std::string::npos);
}

}  // namespace
}  // namespace swiftlet::mission
