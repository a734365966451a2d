// SPDX-License-Identifier: Apache-2.0
// The PAMPC missions' state machines driven by an ideal vehicle that follows the reference
// exactly: mode order, the published segments (circle radius, height, facing the point of
// interest; the pose jump; the rounded rectangle and the switching light spot).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "core/msg/reference_sampling.hpp"
#include "pipelines/mission/pampc_circle_mission.hpp"
#include "pipelines/mission/pampc_darkness_mission.hpp"
#include "pipelines/mission/pampc_hover_to_hover_mission.hpp"

namespace swiftlet::mission {
namespace {

using msg::MissionMode;

struct Flight {
  std::vector<MissionMode> modes{MissionMode::Idle};
  std::vector<Mission::Output> outputs;
  std::vector<int64_t> stamps;
  bool done = false;
};

// 50 Hz mission steps; the vehicle is wherever the last reference says.
Flight fly(Mission& m, Eigen::Vector3d p0, int64_t t_max_ns) {
  Flight f;
  msg::StateEstimate x;
  x.valid = true;
  x.p_WB = p0;
  for (int64_t t = 0; t < t_max_ns && !f.done; t += 20'000'000) {
    const auto out = m.step({.estimate = x}, t);
    if (out.mode != f.modes.back()) f.modes.push_back(out.mode);
    f.done = out.done;
    f.outputs.push_back(out);
    f.stamps.push_back(t);
    if (out.reference.armed) {
      const msg::ReferenceState r = msg::sample(out.reference, t + 20'000'000);
      x.p_WB = r.p_W;
      x.v_WB = r.v_W;
      x.q_WB = Eigen::AngleAxisd(r.yaw_rad, Eigen::Vector3d::UnitZ());
    }
  }
  return f;
}

TEST(PampcCircleMission, FliesTheLapsFacingThePointOfInterest) {
  PampcCircleParams p;
  p.poi_W = {1.0, -1.0, 0.3};
  p.radius_m = 2.0;
  p.height_m = 1.4;
  p.speed_mps = 3.0;
  p.laps = 2;
  PampcCircleMission m(p);
  const Flight f = fly(m, {3.0, -1.0, 0.0}, 60'000'000'000);  // on the circle's vertical, φ0 = 0
  ASSERT_TRUE(f.done);
  const std::vector<MissionMode> expected{MissionMode::Idle, MissionMode::Takeoff, MissionMode::Hover,
                                          MissionMode::Track, MissionMode::Hover};
  EXPECT_EQ(f.modes, expected);
  // Cruising the fit is ~mm; a window over a speed ramp (C2, not a quintic) is off by ~cm.
  double max_radius_err = 0.0, max_radius_err_cruise = 0.0, max_speed = 0.0, max_yaw_err = 0.0;
  int track_steps = 0;
  for (size_t i = 0; i < f.outputs.size(); ++i) {
    const auto& o = f.outputs[i];
    if (o.mode != MissionMode::Track) continue;
    ++track_steps;
    EXPECT_TRUE(o.reference.has_poi);
    EXPECT_FALSE(o.reference.heading_free);
    EXPECT_EQ(o.reference.poi_W, p.poi_W);
    EXPECT_NEAR(o.reference.duration_s, p.window_s, 1e-12);
    const double tau = 0.02 * track_steps;
    const bool cruise = tau > p.ramp_s + 0.1 && tau < m.profile().duration_s() - p.ramp_s - 2.3;
    // Over the MPC's 2 s horizon from the next MPC tick, the segment stays on the circle.
    for (int k = 0; k <= 20; ++k) {
      const msg::ReferenceState r = msg::sample(o.reference, f.stamps[i] + 10'000'000 + k * 100'000'000);
      const Eigen::Vector2d d = r.p_W.head<2>() - p.poi_W.head<2>();
      max_radius_err = std::max(max_radius_err, std::abs(d.norm() - p.radius_m));
      if (cruise) max_radius_err_cruise = std::max(max_radius_err_cruise, std::abs(d.norm() - p.radius_m));
      EXPECT_NEAR(r.p_W.z(), p.height_m, 5e-3);
      max_speed = std::max(max_speed, r.v_W.norm());
      if (k == 0) {
        const double facing = std::atan2(-d.y(), -d.x());
        max_yaw_err = std::max(max_yaw_err, std::abs(std::remainder(r.yaw_rad - facing, 2 * std::numbers::pi)));
      }
    }
  }
  // Two laps at 3 m/s (8.4 s) plus the ramps' extra 1.5 s.
  EXPECT_NEAR(track_steps * 0.02, 2 * 2 * std::numbers::pi * 2.0 / 3.0 + p.ramp_s, 0.05);
  EXPECT_LT(max_radius_err_cruise, 3e-3);
  EXPECT_LT(max_radius_err, 0.03);
  EXPECT_GT(max_speed, 3.0);
  EXPECT_LT(max_speed, 3.3);
  EXPECT_LT(max_yaw_err, 0.02);
  // Ends at rest where the laps began.
  const msg::ReferenceState end = msg::sample(f.outputs.back().reference, f.stamps.back());
  EXPECT_LT((end.p_W - Eigen::Vector3d(3.0, -1.0, 1.4)).norm(), 1e-3);
  EXPECT_LT(end.v_W.norm(), 1e-6);
}

TEST(PampcCircleMission, NoPointOfInterestBeforeTakeoffEnds) {
  PampcCircleMission m(PampcCircleParams{});
  const Flight f = fly(m, {2.0, 0.0, 0.0}, 4'000'000'000);
  for (const auto& o : f.outputs) {
    if (o.mode == MissionMode::Idle || o.mode == MissionMode::Takeoff) {
      EXPECT_FALSE(o.reference.has_poi);
    }
  }
}

TEST(PampcHoverToHoverMission, StepJumpToP2AtEqualHeight) {
  PampcHoverToHoverParams p;
  PampcHoverToHoverMission m(p);
  const Flight f = fly(m, {0.0, 0.0, 0.0}, 30'000'000'000);
  ASSERT_TRUE(f.done);
  const std::vector<MissionMode> expected{MissionMode::Idle, MissionMode::Takeoff, MissionMode::Hover,
                                          MissionMode::Track, MissionMode::Hover};
  EXPECT_EQ(f.modes, expected);
  EXPECT_NEAR(m.heading_rad(), std::numbers::pi / 2, 1e-12);  // towards p2 (+y)
  bool saw_track = false;
  for (size_t i = 0; i < f.outputs.size(); ++i) {
    const auto& o = f.outputs[i];
    if (o.mode == MissionMode::Hover || o.mode == MissionMode::Track) {
      EXPECT_TRUE(o.reference.has_poi);
      EXPECT_EQ(o.reference.poi_W, p.poi_W);
    }
    if (o.mode == MissionMode::Track && !saw_track) {
      saw_track = true;
      // A step: the reference is p2 at once, at rest.
      const msg::ReferenceState r = msg::sample(o.reference, f.stamps[i]);
      EXPECT_EQ(r.p_W, p.p2_W);
      EXPECT_EQ(r.v_W, Eigen::Vector3d::Zero());
    }
  }
  EXPECT_TRUE(saw_track);
}

TEST(PampcHoverToHoverMission, MinJerkJumpTakesJumpTime) {
  PampcHoverToHoverParams p;
  p.jump = PampcHoverToHoverParams::Jump::MinJerk;
  p.jump_time_s = 1.2;
  PampcHoverToHoverMission m(p);
  const Flight f = fly(m, {0.0, 0.0, 0.0}, 30'000'000'000);
  ASSERT_TRUE(f.done);
  for (size_t i = 0; i < f.outputs.size(); ++i) {
    if (f.outputs[i].mode != MissionMode::Track) continue;
    const msg::ReferenceState r0 = msg::sample(f.outputs[i].reference, f.stamps[i]);
    const msg::ReferenceState r_mid = msg::sample(f.outputs[i].reference, f.stamps[i] + 600'000'000);
    EXPECT_LT((r0.p_W - p.p1_W).norm(), 1e-9);
    EXPECT_NEAR(r_mid.p_W.y(), 0.5 * (p.p1_W.y() + p.p2_W.y()), 1e-9);  // min-jerk is symmetric
    EXPECT_NEAR(r_mid.p_W.z(), p.p1_W.z(), 1e-12);
    break;
  }
}

TEST(RoundedRectangle, ClosedC1TrackCuttingEachCornerByCornerM) {
  const Eigen::Vector3d c(1.0, 2.0, 1.5);
  const RoundedRectangle track(c, {4.0, 3.0}, 1.0);
  // Sides less the cut corners plus four turns.
  const double turn = (track.lap_m() - (2 * (4.0 + 3.0) - 8 * 1.0)) / 4;
  EXPECT_GT(turn, std::numbers::pi / 2 * 1.0);  // longer than a quarter circle of radius 1 would be
  EXPECT_LT(turn, 2.0);                          // shorter than the two cut legs
  EXPECT_LT((track.position(0.0) - Eigen::Vector3d(3.0, 2.0, 1.5)).norm(), 1e-12);   // middle of side 1
  EXPECT_LT((track.position(track.lap_m()) - track.position(0.0)).norm(), 1e-9);    // closed
  // Turn ends: 1 m before and after the waypoint (5, 2).
  EXPECT_LT((track.position(1.0) - Eigen::Vector3d(4.0, 2.0, 1.5)).norm(), 1e-9);
  EXPECT_LT((track.position(1.0 + turn) - Eigen::Vector3d(5.0, 3.0, 1.5)).norm(), 1e-9);
  // Unit speed in arc length, and continuous curvature (second differences change smoothly).
  const double h = 1e-3;
  double max_curv = 0.0, max_dcurv = 0.0, prev_curv = 0.0;
  for (double s = h; s < track.lap_m() - h; s += h) {
    const Eigen::Vector3d d1 = (track.position(s + h) - track.position(s - h)) / (2 * h);
    const double curv = ((track.position(s + h) - 2 * track.position(s) + track.position(s - h)) / (h * h)).norm();
    EXPECT_NEAR(d1.norm(), 1.0, 1e-5);  // central difference: 1 − κ²h²/6
    if (s > 2 * h) max_dcurv = std::max(max_dcurv, std::abs(curv - prev_curv));
    max_curv = std::max(max_curv, curv);
    prev_curv = curv;
  }
  EXPECT_NEAR(max_curv, track.max_curvature_1pm(), 0.01);
  EXPECT_LT(max_dcurv, 0.02);  // no curvature jump where turns meet sides (C2 path)
}

TEST(PampcDarknessMission, HeadingFreeAndTheSpotSwitchesAlongTheTrack) {
  PampcDarknessParams p;
  PampcDarknessMission m(p);
  const Flight f = fly(m, m.track_W(0.0) - Eigen::Vector3d(0, 0, 1.5), 60'000'000'000);
  ASSERT_TRUE(f.done);
  const std::vector<MissionMode> expected{MissionMode::Idle, MissionMode::Takeoff, MissionMode::Hover,
                                          MissionMode::Track, MissionMode::Hover};
  EXPECT_EQ(f.modes, expected);
  int switches = 0, on_a = 0, on_b = 0;
  Eigen::Vector3d last = Eigen::Vector3d::Constant(1e9);
  for (const auto& o : f.outputs) {
    if (o.mode != MissionMode::Track) continue;
    EXPECT_TRUE(o.reference.heading_free);
    EXPECT_TRUE(o.reference.has_poi);
    EXPECT_TRUE(o.reference.poi_W == p.spot_a_W || o.reference.poi_W == p.spot_b_W);
    (o.reference.poi_W == p.spot_a_W ? on_a : on_b)++;
    if (last.x() < 1e8 && o.reference.poi_W != last) ++switches;
    last = o.reference.poi_W;
  }
  // Start mid-way along the first side (x = 2, between the spots): one lap crosses the bisector x = 2
  // on the far side and again back at the start.
  EXPECT_GE(switches, 2);
  EXPECT_LE(switches, 3);
  EXPECT_GT(on_a, 100);
  EXPECT_GT(on_b, 100);
}

}  // namespace
}  // namespace swiftlet::mission
