// SPDX-License-Identifier: Apache-2.0
// fold_gap's state machine in camera mode with an ideal vehicle: sightings of the gap at the
// approach point replace the configured gap (position, axes, size), the morphology is chosen for
// the measured opening and the passage planned through it; without sightings nothing is tried.
#include "pipelines/mission/fold_gap_mission.hpp"

#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "core/msg/reference_sampling.hpp"
#include "core/msg/time.hpp"
#include "../control/test_vehicle.hpp"

namespace swiftlet::mission {
namespace {

constexpr int64_t kMs = 1'000'000;

msg::VehicleDescription foldable() {
  msg::VehicleDescription v = control::test::foldable_vehicle();
  v.l_pivot_m = 0.054;  // config/vehicles/foldable_580g.yaml
  v.b_arm_m = 0.0951;
  v.theta_rad = control::test::kThetaX;
  return v;
}

struct Flight {
  std::vector<msg::MissionMode> modes{msg::MissionMode::Idle};
  std::vector<Eigen::Vector3d> path;
};

// Flies the mission with a camera that sees `truth` whenever the vehicle hovers within 2 m of it.
Flight fly(FoldGapMission& m, const msg::GapDescription& truth, bool camera_sees) {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> n(0.0, 0.003);
  msg::StateEstimate x;
  x.valid = true;
  x.p_WB = Eigen::Vector3d(0, 0, 0.05);
  x.q_WB = Eigen::Quaterniond::Identity();
  Flight f;
  for (int64_t t = 0; t < 60'000 * kMs; t += 20 * kMs) {
    std::vector<msg::GapSighting> seen;
    if (camera_sees && (x.p_WB - truth.center_W).norm() < 2.0 && t % (40 * kMs) == 0) {
      msg::GapSighting s;
      s.header.stamp_ns = t;
      s.center_W = truth.center_W + Eigen::Vector3d(n(rng), n(rng), n(rng));
      Eigen::Matrix3d R = truth.R_WG();
      if (t % (80 * kMs) == 0) R = R * Eigen::Vector3d(-1.0, -1.0, 1.0).asDiagonal();  // a symmetric twin
      s.q_WG = Eigen::Quaterniond(R);
      s.width_m = truth.width_m + n(rng);
      s.height_m = truth.height_m + n(rng);
      seen.push_back(s);
    }
    const Mission::Output o = m.step({.estimate = x, .gaps = seen}, t);
    if (o.mode != f.modes.back()) f.modes.push_back(o.mode);
    if (o.done) break;
    const msg::ReferenceState ref = msg::sample(o.reference, t + 20 * kMs);
    x.p_WB = ref.p_W;
    x.v_WB = ref.v_W;
    f.path.push_back(x.p_WB);
  }
  return f;
}

TEST(FoldGapMission, PlansThroughTheSightedGapNotTheConfiguredOne) {
  msg::GapDescription told;  // a 50 cm window: X (37 cm) fits it
  told.center_W = Eigen::Vector3d(3.0, 0.0, 1.5);
  told.roll_deg = 90.0;
  told.width_m = 0.8;
  told.height_m = 0.5;
  msg::GapDescription truth = told;  // 30 cm, moved
  truth.center_W += Eigen::Vector3d(0.1, 0.15, 0.1);
  truth.height_m = 0.3;
  FoldGapMissionParams p;
  FoldGapMission m(p, told, foldable(), nullptr, FoldGapMission::End::Land, FoldGapMission::Gap::Sighted);
  const Flight f = fly(m, truth, true);
  EXPECT_EQ(m.choice().name, "H");
  EXPECT_FALSE(m.gap_unseen());
  const auto& e = m.gap_estimate();
  EXPECT_GT(e.sightings, 20);
  EXPECT_LT((e.center_W - truth.center_W).norm(), 0.005);
  EXPECT_NEAR(e.height_m, 0.30, 0.003);
  EXPECT_GT(std::abs(e.R_WG.col(2).dot(truth.R_WG().col(2))), 0.9999);
  EXPECT_GT(std::abs(e.R_WG.col(0).dot(truth.R_WG().col(0))), 0.9999);
  // The vehicle crossed the gap's plane at the sighted centre.
  bool crossed = false;
  for (size_t i = 1; i < f.path.size(); ++i) {
    if (f.path[i - 1].x() < truth.center_W.x() && f.path[i].x() >= truth.center_W.x()) {
      crossed = true;
      EXPECT_LT((f.path[i].tail<2>() - truth.center_W.tail<2>()).norm(), 0.01);
    }
  }
  EXPECT_TRUE(crossed);
  EXPECT_EQ(f.modes.back(), msg::MissionMode::Land);  // an ideal vehicle has no ground contact to stop on

  // The same gap known (oracle): it trusts the configuration and stays in X.
  FoldGapMission known(p, told, foldable(), nullptr);
  fly(known, truth, false);
  EXPECT_EQ(known.choice().name, "current");
}

TEST(FoldGapMission, WithoutSightingsItLandsBeforeTheGap) {
  msg::GapDescription told;
  told.center_W = Eigen::Vector3d(3.0, 0.0, 1.5);
  told.roll_deg = 90.0;
  told.width_m = 0.8;
  told.height_m = 0.3;
  FoldGapMission m(FoldGapMissionParams{}, told, foldable(), nullptr, FoldGapMission::End::Land, FoldGapMission::Gap::Sighted);
  const Flight f = fly(m, told, false);
  EXPECT_TRUE(m.gap_unseen());
  EXPECT_FALSE(m.choice().found);
  for (const auto& p : f.path) EXPECT_LT(p.x(), 2.0);
  EXPECT_EQ(f.modes.back(), msg::MissionMode::Land);  // an ideal vehicle has no ground contact to stop on
}

}  // namespace
}  // namespace swiftlet::mission
