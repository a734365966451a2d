// SPDX-License-Identifier: Apache-2.0
// App. C's time-optimal side-step (C.5–C.6) as the avoidance flies it: an obstacle in the corridor
// ahead starts a bang-bang over exactly the lateral distance that clears it, away from it, with
// the longitudinal velocity kept; its reference integrates to (d, 0) at t_s = 2√(d/ū); obstacles
// outside the corridor, behind, above, or an immobile vehicle's heading decide nothing wrongly;
// the overlay holds the offset while the obstacle is alongside and ends after it.
#include <gtest/gtest.h>

#include <cmath>

#include "core/msg/gravity.hpp"
#include "core/msg/time.hpp"
#include "pipelines/analysis/latency_model.hpp"
#include "pipelines/planning/lateral_evasion.hpp"
#include "pipelines/planning/obstacle_avoidance.hpp"

namespace swiftlet::planning {
namespace {

constexpr double kU = 10.0;   // ū
constexpr double kRv = 0.25;  // r_v
constexpr double kRo = 0.25;  // r_o

Obstacle sphere_at(const Eigen::Vector3d& c, double r = kRo) {
  Obstacle o;
  o.ellipsoid.c = c;
  o.ellipsoid.A = Eigen::Matrix3d::Identity() / (r * r);
  return o;
}

LateralEvasionParams params() {
  LateralEvasionParams p;
  p.accel_mps2 = kU;
  p.vehicle_radius_m = kRv;
  return p;
}

// The vehicle at (x, y, 1.5) flying along +x at 5 m/s, at t_s, the one obstacle o.
EvasionInput flying(double x, double t_s, const Obstacle& o, double y = 0.0) {
  static Obstacle storage;
  storage = o;
  EvasionInput in;
  in.t_ns = s_to_ns(t_s);
  in.p_WB = Eigen::Vector3d(x, y, 1.5);
  in.v_WB = Eigen::Vector3d(5, 0, 0);
  in.obstacles = {&storage, 1};
  return in;
}

TEST(LateralEvasion, HeadOnItSideStepsLeftOverRvPlusRoWithTheBangBangOfC6) {
  LateralEvasion ev(params());
  const Obstacle o = sphere_at({10, 0, 1.5});
  const EvasionOutput first = ev.step(flying(6.0, 1.0, o));
  ASSERT_TRUE(first.started);
  ASSERT_TRUE(first.active);
  const double d = kRo + kRv;
  EXPECT_NEAR(ev.displacement_m(), d, 1e-12);
  EXPECT_NEAR(ev.switching_time_s(), std::sqrt(d / kU), 1e-12);  // t̂ of (C.6)
  EXPECT_NEAR(first.reference.a_W.y(), kU, 1e-12);
  EXPECT_NEAR(first.clearance_m, -d, 1e-9);  // head-on: d inside the corridor
  // A vehicle that realizes the command exactly (a double integrator, 1 kHz): the switching
  // curve reverses the input at t̂ and the vehicle comes to rest at d at t_s = 2t̂, as (C.6) and
  // the model's own integration say; the longitudinal 5 m/s is kept all along.
  const double t_hat = ev.switching_time_s();
  double y = 0.0, vy = 0.0, t = 1.0, t_switch = -1.0, t_rest = -1.0;
  EvasionOutput out = first;
  for (int k = 0; k < 2000 && t_rest < 0.0; ++k) {
    const double a = out.reference.a_W.y();
    y += vy * 1e-3 + 0.5 * a * 1e-6;
    vy += a * 1e-3;
    t += 1e-3;
    EvasionInput in = flying(6.0 + 5.0 * (t - 1.0), t, o, y);
    in.v_WB.y() = vy;
    out = ev.step(in);
    // the reference is the vehicle's own lateral state, the longitudinal line, the start's height
    if (ev.phase() != LateralEvasion::Phase::Hold) {
      EXPECT_DOUBLE_EQ(out.reference.v_W.y(), vy);
    }
    EXPECT_NEAR(out.reference.p_W.x(), 6.0 + 5.0 * (t - 1.0), 1e-6);
    EXPECT_NEAR(out.reference.v_W.x(), 5.0, 1e-12);
    EXPECT_NEAR(out.reference.p_W.z(), 1.5, 1e-12);
    if (t_switch < 0.0 && out.reference.a_W.y() < 0.0) t_switch = t - 1.0;
    if (ev.phase() == LateralEvasion::Phase::Hold) t_rest = t - 1.0;
  }
  EXPECT_NEAR(t_switch, t_hat, 2e-3);
  EXPECT_NEAR(t_rest, 2.0 * t_hat, 2e-3);
  EXPECT_NEAR(y, d, 0.01);
  const analysis::LateralState lat = analysis::bang_bang_state(2.0 * t_hat, {.accel_mps2 = kU, .radius_m = d});
  EXPECT_NEAR(y, lat.p_m, 0.01);
  EXPECT_NEAR(vy, 0.0, 2.0 * kU * 1e-3);
  EXPECT_TRUE(out.active);
}

TEST(LateralEvasion, ItStepsAwayFromAnOffsetObstacleOnlyAsFarAsClearsIt) {
  LateralEvasion ev(params());
  const EvasionOutput out = ev.step(flying(6.0, 1.0, sphere_at({10, 0.2, 1.5})));
  ASSERT_TRUE(out.started);
  EXPECT_NEAR(ev.displacement_m(), kRo + kRv - 0.2, 1e-12);
  EXPECT_LT(out.reference.a_W.y(), 0.0);  // to the right, away from it
}

TEST(LateralEvasion, ObstaclesOutsideTheCorridorBehindOrAboveStartNothing) {
  for (const Eigen::Vector3d& c : {Eigen::Vector3d(10, 0.51, 1.5), Eigen::Vector3d(10, -0.51, 1.5),
                                   Eigen::Vector3d(5.0, 0, 1.5), Eigen::Vector3d(10, 0, 2.01)}) {
    LateralEvasion ev(params());
    const EvasionOutput out = ev.step(flying(6.0, 1.0, sphere_at(c)));
    EXPECT_FALSE(out.started) << c.transpose();
    EXPECT_FALSE(out.active) << c.transpose();
  }
  // Not yet passed: the centre behind the vehicle's but the obstacle still overlapping it.
  LateralEvasion ev(params());
  EXPECT_TRUE(ev.step(flying(6.0, 1.0, sphere_at({5.6, 0, 1.5}))).started);
}

TEST(LateralEvasion, TheOverlayHoldsTheOffsetAlongsideAndEndsHoldSAfterThePass) {
  LateralEvasionParams p = params();
  p.hold_s = 0.3;
  LateralEvasion ev(p);
  const Obstacle o = sphere_at({10, 0, 1.5});
  ASSERT_TRUE(ev.step(flying(6.0, 1.0, o)).started);
  // At d and at rest laterally (x = 9.8): the side-step holds there, no new one starts, and eases
  // out by ease_out_m beyond d within ease_s.
  const double d = kRo + kRv;
  const EvasionOutput at_rest = ev.step(flying(9.8, 1.8, o, d));
  EXPECT_TRUE(at_rest.active);
  EXPECT_FALSE(at_rest.started);
  EXPECT_EQ(ev.phase(), LateralEvasion::Phase::Hold);
  EXPECT_NEAR(at_rest.reference.p_W.y(), d, 1e-9);
  const EvasionOutput alongside = ev.step(flying(10.4, 2.0, o, d));
  EXPECT_TRUE(alongside.active);
  EXPECT_FALSE(alongside.started);
  EXPECT_NEAR(alongside.reference.p_W.y(), d + p.ease_out_m, 1e-9);
  EXPECT_NEAR(alongside.reference.v_W.y(), 0.0, 1e-12);
  // Last alongside at 2.0 s; passed at 2.2 s (x = 11 > 10 + r_o + r_v): on until 2.0 + hold_s.
  EXPECT_TRUE(ev.step(flying(11.0, 2.2, o, d)).active);
  EXPECT_FALSE(ev.step(flying(11.0, 2.31, o, d)).active);
  EXPECT_FALSE(ev.manoeuvring());
}

TEST(LateralEvasion, HoveringTheCorridorIsTheHeadingAndWithoutAccelerationNothingStarts) {
  LateralEvasion ev(params());
  EvasionInput in = flying(6.0, 1.0, sphere_at({6.0, 3.0, 1.5}));
  in.v_WB.setZero();
  in.heading_W = Eigen::Vector3d::UnitY();
  EXPECT_TRUE(ev.step(in).started);
  LateralEvasionParams none = params();
  none.accel_mps2 = 0.0;
  LateralEvasion off(none);
  EXPECT_FALSE(off.step(flying(6.0, 1.0, sphere_at({10, 0, 1.5}))).active);
}

// Through the avoidance pipeline: D.12-style points of a sphere → tracker → ellipsoid → side-step,
// ū from the tilt limit where left 0.
TEST(ObstacleAvoidanceEvade, ADetectedObstacleAheadGivesTheSideStepsReference) {
  ObstacleAvoidanceParams p;
  p.method = ObstacleAvoidanceParams::Method::Evade;
  p.evade.vehicle_radius_m = kRv;
  ObstacleAvoidance av(p);
  EXPECT_NEAR(av.params().evade.accel_mps2, kGravity_mps2 * std::tan(p.max_tilt_rad), 1e-12);
  const Eigen::Vector3d c(10, 0, 1.5);
  ObstacleInW o;
  o.p_W = c;
  o.points_W = {c + Eigen::Vector3d(kRo, 0, 0), c - Eigen::Vector3d(kRo, 0, 0), c + Eigen::Vector3d(0, kRo, 0),
                c - Eigen::Vector3d(0, kRo, 0), c + Eigen::Vector3d(0, 0, 1), c - Eigen::Vector3d(0, 0, 1)};
  av.add_detection(s_to_ns(1.0), {&o, 1});
  AvoidanceInput in;
  in.t_ns = s_to_ns(1.0);
  in.p_WB = Eigen::Vector3d(6, 0, 1.5);
  in.v_WB = Eigen::Vector3d(5, 0, 0);
  const AvoidanceOutput out = av.step(in);
  ASSERT_TRUE(out.active);
  EXPECT_TRUE(out.has_reference);
  EXPECT_TRUE(out.evasion_started);
  EXPECT_NEAR(av.evasion().displacement_m(), kRo + kRv, 2e-3);  // the ellipsoid's half-width across: r_o
  EXPECT_GT(out.reference.a_W.y(), 0.0);
}

}  // namespace
}  // namespace swiftlet::planning
