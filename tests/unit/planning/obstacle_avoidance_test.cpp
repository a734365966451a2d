// SPDX-License-Identifier: Apache-2.0
// The avoidance pipeline (D.3.2 as the dodge task runs it): located obstacles in W per detection →
// tracks with velocity → ellipsoids → the field around the mission's set-point. A ball thrown
// head-on switches the overlay on with an upward dodge; with nothing seen the command is the
// set-point's motion plus the attraction; the overlay ends release_s after the last force; a
// steady detection stream allocates nothing.
#include <gtest/gtest.h>

#include <array>

#include "core/msg/time.hpp"
#include "pipelines/planning/obstacle_avoidance.hpp"

namespace swiftlet::planning {
namespace {

// The six D.12 points of a 10 cm ball centred at c (four rim points across the view, front, back).
ObstacleInW ball_at(const Eigen::Vector3d& c) {
  constexpr double r = 0.1;
  ObstacleInW o;
  o.p_W = c;
  o.points_W = {c + Eigen::Vector3d(0, r, r), c + Eigen::Vector3d(0, -r, r), c + Eigen::Vector3d(0, r, -r),
                c + Eigen::Vector3d(0, -r, -r), c + Eigen::Vector3d(-r, 0, 0), c + Eigen::Vector3d(r, 0, 0)};
  return o;
}

AvoidanceInput hovering_at(const Eigen::Vector3d& p, int64_t t_ns) {
  AvoidanceInput in;
  in.t_ns = t_ns;
  in.p_WB = p;
  in.p_ref_W = p;
  return in;
}

TEST(ObstacleAvoidance, NothingSeenFliesTheSetPointsMotion) {
  ObstacleAvoidance avoidance{ObstacleAvoidanceParams{}};
  AvoidanceInput in = hovering_at(Eigen::Vector3d(0, 0, 1.5), kNsPerMs);
  in.v_ref_W = Eigen::Vector3d(1.5, 0, 0);
  in.p_ref_W = in.p_WB + Eigen::Vector3d(0.2, 0, 0);  // behind the set-point: the attraction pulls on
  const AvoidanceOutput out = avoidance.step(in);
  EXPECT_FALSE(out.active);
  EXPECT_EQ(out.tracks, 0);
  EXPECT_GT(out.v_cmd_W.x(), 1.5);  // v_ref plus F_a towards the set-point
  EXPECT_NEAR(out.v_cmd_W.y(), 0.0, 1e-12);
}

TEST(ObstacleAvoidance, ABallThrownHeadOnIsDodgedUpwardsAndReleased) {
  ObstacleAvoidanceParams params;
  ObstacleAvoidance avoidance{params};
  const Eigen::Vector3d p_WB(0, 0, 1.5);
  const Eigen::Vector3d v_ball(-7.0, 0.0, 0.0);
  AvoidanceOutput out;
  int64_t t = 0;
  // 1 kHz detections of a ball flying at the vehicle from 2.5 m until 1 m away.
  for (int k = 0; k < 215; ++k) {
    t = (k + 1) * kNsPerMs;
    const ObstacleInW o = ball_at(Eigen::Vector3d(2.5, 0, 1.5) + v_ball * ns_to_s(t));
    avoidance.add_detection(t, std::span(&o, 1));
    out = avoidance.step(hovering_at(p_WB, t));
  }
  ASSERT_EQ(out.tracks, 1);
  EXPECT_NEAR(avoidance.tracker().track(0).v_W.x(), v_ball.x(), 0.5);  // the filter learned the throw
  EXPECT_TRUE(out.active);
  EXPECT_GT(out.max_force_mps, params.min_force_mps);
  // Straight at the vehicle, θ falls back to the perpendicular closest to up, and F_z is upward only.
  EXPECT_GT(out.v_cmd_W.z(), 1.0);
  EXPECT_LT(out.min_eta_m, params.field.eta0_m);
  // Nothing more is seen: the track is dropped after max_age_s, the overlay ends release_s after.
  const int64_t last_force = t;
  for (; t < last_force + s_to_ns(params.tracker.max_age_s + params.release_s) + 10 * kNsPerMs; t += kNsPerMs) {
    out = avoidance.step(hovering_at(p_WB, t));
  }
  EXPECT_EQ(out.tracks, 0);
  EXPECT_FALSE(out.active);
}

TEST(ObstacleAvoidance, AStaticObjectExertsNoForce) {
  // D.19 scales the repulsion by the obstacle's speed: the ground's texture mistaken for an
  // obstacle while the vehicle climbs does not make it dodge.
  ObstacleAvoidance avoidance{ObstacleAvoidanceParams{}};
  AvoidanceOutput out;
  for (int k = 1; k <= 100; ++k) {
    const ObstacleInW o = ball_at(Eigen::Vector3d(0.8, 0.1, 1.4));
    avoidance.add_detection(k * kNsPerMs, std::span(&o, 1));
    out = avoidance.step(hovering_at(Eigen::Vector3d(0, 0, 1.5), k * kNsPerMs));
  }
  EXPECT_EQ(out.tracks, 1);
  EXPECT_FALSE(out.active);
}

}  // namespace
}  // namespace swiftlet::planning
