// SPDX-License-Identifier: Apache-2.0
// The tour state machine with an ideal vehicle (it flies its reference exactly) and a down camera
// that sees a parked pad beyond the gap within its footprint: the gap leg folds and passes, the
// landing leg takes over in the air exactly where the gap leg holds (no jump in the reference),
// the arms go back to the vehicle's own morphology, and it lands on the pad.
#include "pipelines/mission/tour_mission.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "core/msg/reference_sampling.hpp"
#include "core/msg/time.hpp"
#include "../control/test_vehicle.hpp"

namespace swiftlet::mission {
namespace {

constexpr int64_t kMs = 1'000'000;

msg::GapDescription window() {
  msg::GapDescription g;  // config/missions/tour.yaml's
  g.center_W = Eigen::Vector3d(3.0, 0.0, 1.5);
  g.roll_deg = 90.0;
  g.pitch_deg = 0.0;
  g.width_m = 0.8;
  g.height_m = 0.3;
  return g;
}

TEST(TourMission, HandsOverInTheAirFromTheGapLegToTheLandingLegAndLands) {
  msg::VehicleDescription v = control::test::foldable_vehicle();
  v.l_pivot_m = 0.054;  // config/vehicles/foldable_580g.yaml
  v.b_arm_m = 0.0951;
  v.theta_rad = control::test::kThetaX;
  TourMissionParams p;
  p.landing.explore_height_m = 5.0;
  p.landing.area_lo_W = Eigen::Vector3d(6.0, -8.0, 0.0);
  p.landing.area_hi_W = Eigen::Vector3d(22.0, 8.0, 0.0);
  p.landing.lawnmower_spacing_m = 8.0;
  TourMission m(p, window(), v, nullptr);
  const Eigen::Vector3d pad(15.0, 3.0, 0.0);

  msg::StateEstimate x;
  x.valid = true;
  x.p_WB = Eigen::Vector3d(0, 0, 0.05);
  x.q_WB = Eigen::Quaterniond::Identity();
  std::vector<msg::MissionMode> modes{msg::MissionMode::Idle};
  std::vector<msg::TargetDetection> detections;
  bool folded = false, landed = false;
  int changes_at_handover = 0;
  for (int64_t t = 0; t < 150'000 * kMs && !landed; t += 20 * kMs) {
    const double h = x.p_WB.z() - pad.z();
    if (t % (50 * kMs) == 0 && (x.p_WB.head<2>() - pad.head<2>()).norm() < 0.8 * h && h > 0.5) {
      msg::TargetDetection d;
      d.header.stamp_ns = t;
      d.p_W = pad;
      detections.push_back(d);
    }
    msg::RangeSample r;
    r.header.stamp_ns = t;
    r.valid = true;
    r.range_m = (x.p_WB.head<2>() - pad.head<2>()).cwiseAbs().maxCoeff() < 0.75 ? h : x.p_WB.z();
    const TourMission::Leg before = m.leg();
    const Mission::Output o = m.step({.estimate = x, .detections = detections, .ranges = {&r, 1}}, t);
    detections.clear();
    ASSERT_TRUE(o.commands_arms);
    if (o.mode == msg::MissionMode::GapTraverse) {
      folded = true;
      EXPECT_NE(o.arm_target_rad, v.theta_rad);  // through the window folded (H)
    }
    if (before == TourMission::Leg::Gap && m.leg() == TourMission::Leg::Landing) {
      // The climb starts where the gap leg held: beyond the gap, at the window's height.
      const Eigen::Vector3d spot = m.gap_leg().landing_spot_W();
      EXPECT_LT((msg::sample(o.reference, t).p_W - spot).norm(), 1e-9);
      EXPECT_GT(spot.x(), 3.0);
      EXPECT_EQ(o.mode, msg::MissionMode::Takeoff);
      changes_at_handover += o.mode_changed ? 1 : 0;
    }
    if (m.leg() == TourMission::Leg::Landing) {
      EXPECT_EQ(o.arm_target_rad, v.theta_rad);
    }
    if (o.mode != modes.back()) {
      EXPECT_TRUE(o.mode_changed) << msg::to_string(o.mode);
      modes.push_back(o.mode);
    }
    landed = o.done;
    if (!landed) {
      const msg::ReferenceState ref = msg::sample(o.reference, t + 20 * kMs);
      x.p_WB = ref.p_W;
      x.v_WB = ref.v_W;
    }
  }
  EXPECT_TRUE(folded);
  EXPECT_EQ(changes_at_handover, 1);
  ASSERT_TRUE(landed);
  EXPECT_LT((x.p_WB.head<2>() - pad.head<2>()).norm(), 0.2);
  const std::vector<msg::MissionMode> expected{
      msg::MissionMode::Idle,  msg::MissionMode::Takeoff, msg::MissionMode::GapApproach, msg::MissionMode::Fold,
      msg::MissionMode::GapTraverse, msg::MissionMode::Hover, msg::MissionMode::Unfold, msg::MissionMode::Hover,
      msg::MissionMode::Takeoff, msg::MissionMode::Explore};
  ASSERT_GE(modes.size(), expected.size());
  for (size_t i = 0; i < expected.size(); ++i) EXPECT_EQ(modes[i], expected[i]) << i;
  EXPECT_EQ(modes.back(), msg::MissionMode::Landed);
}

}  // namespace
}  // namespace swiftlet::mission
