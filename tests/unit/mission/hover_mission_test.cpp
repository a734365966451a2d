// SPDX-License-Identifier: Apache-2.0
// The hover state machine driven by an ideal vehicle that follows the reference exactly.
#include "pipelines/mission/hover_mission.hpp"

#include <gtest/gtest.h>

#include "core/msg/reference_sampling.hpp"

namespace swiftlet::mission {
namespace {

using msg::MissionMode;

TEST(HoverMission, RunsTakeoffHoverLandInOrder) {
  HoverMissionParams p;
  p.idle_s = 0.5;
  p.takeoff_height_m = 1.0;
  p.waypoint_offset_m = {1.0, 0.0, 0.0};
  p.hover_time_s = 2.0;
  HoverMission m(p);
  msg::StateEstimate x;
  x.valid = true;
  x.p_WB = {2.0, 3.0, 0.0};
  std::vector<MissionMode> modes{MissionMode::Idle};
  int64_t t = 0;
  bool done = false;
  double max_z = 0.0;
  for (; t < 40'000'000'000 && !done; t += 20'000'000) {
    const auto out = m.step({.estimate = x}, t);
    if (out.mode != modes.back()) modes.push_back(out.mode);
    done = out.done;
    if (out.reference.armed) {
      // Ideal follower, except the ground stops it.
      const msg::ReferenceState r = msg::sample(out.reference, t);
      x.p_WB = r.p_W;
      x.v_WB = r.v_W;
      if (x.p_WB.z() < 0.0) {
        x.p_WB.z() = 0.0;
        x.v_WB.z() = 0.0;
      }
    }
    max_z = std::max(max_z, x.p_WB.z());
    if (out.mode == MissionMode::Hover && t > 10'000'000'000) {
      EXPECT_NEAR((x.p_WB - Eigen::Vector3d(3.0, 3.0, 1.0)).norm(), 0.0, 1e-6);
    }
  }
  ASSERT_TRUE(done);
  const std::vector<MissionMode> expected{MissionMode::Idle, MissionMode::Takeoff, MissionMode::Hover,
                                          MissionMode::Land, MissionMode::Landed};
  EXPECT_EQ(modes, expected);
  EXPECT_NEAR(max_z, 1.0, 1e-9);
  EXPECT_NEAR(m.hover_point_W().x(), 3.0, 1e-12);
  const auto final_out = m.step({.estimate = x}, t);
  EXPECT_FALSE(final_out.reference.armed);  // motors off after touch-down
}

TEST(HoverMission, WaitsForAValidEstimate) {
  HoverMission m(HoverMissionParams{});
  msg::StateEstimate x;  // invalid
  for (int64_t t = 0; t < 5'000'000'000; t += 20'000'000) {
    const auto out = m.step({.estimate = x}, t);
    EXPECT_EQ(out.mode, MissionMode::Idle);
    EXPECT_FALSE(out.reference.armed);
  }
}

}  // namespace
}  // namespace swiftlet::mission
