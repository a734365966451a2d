// SPDX-License-Identifier: Apache-2.0
// The latency model of App. C on its closed forms: the bang-bang manoeuvre (C.6) meets the
// constraints of (C.5); the limits of zero latency and infinite agility; monotonicity in every
// parameter; (C.8) and (C.9) invert each other; the sensitivities (Sec. C.7) against finite
// differences and Fig. C.5's operating point; the event camera's Δd moves the edge by Δu (C.13)
// and the joint solve meets (C.9) and (C.14) at once; several obstacles (Sec. C.8) reduce to one
// and agree with the obstacle-by-obstacle evaluation; sensing ranges invert their definitions.
#include "pipelines/analysis/latency_model.hpp"

#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>

namespace swiftlet::analysis {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

TEST(LatencyModel, TimeToContactIsRangeOverSpeed) {
  EXPECT_DOUBLE_EQ(time_to_contact_s(6.0, 12.0), 0.5);  // C.3
  EXPECT_DOUBLE_EQ(time_to_contact_s(2.0, 5.0), 0.4);
}

TEST(LatencyModel, BangBangReachesTheSideAtRestInTheMinimumTime) {
  const Agility a{25.0, 0.75};
  const BangBang bb = bang_bang(a);
  EXPECT_DOUBLE_EQ(bb.switch_time_s, std::sqrt(0.75 / 25.0));
  EXPECT_DOUBLE_EQ(bb.avoidance_time_s, 2.0 * bb.switch_time_s);
  EXPECT_DOUBLE_EQ(avoidance_time_s(a), bb.avoidance_time_s);
  // The boundary conditions of (C.5): from rest to p_2 = r, v_2 = 0, half way at the switch.
  const LateralState end = bang_bang_state(bb.avoidance_time_s, a);
  EXPECT_NEAR(end.p_m, 0.75, 1e-12);
  EXPECT_NEAR(end.v_mps, 0.0, 1e-12);
  const LateralState mid = bang_bang_state(bb.switch_time_s, a);
  EXPECT_NEAR(mid.p_m, 0.375, 1e-12);
  EXPECT_NEAR(mid.v_mps, 25.0 * bb.switch_time_s, 1e-12);
  EXPECT_EQ(bang_bang_state(0.0, a).p_m, 0.0);
  EXPECT_EQ(bang_bang_state(10.0, a).p_m, 0.75);
  // The closed form is the integral of u*(t) (C.6) through (C.2): Euler at 1 µs agrees.
  double p = 0.0, v = 0.0;
  const double dt = 1e-6;
  for (double t = 0.0; t < bb.avoidance_time_s - 0.5 * dt; t += dt) {
    const double u = (t + 0.5 * dt) <= bb.switch_time_s ? a.accel_mps2 : -a.accel_mps2;
    p += v * dt + 0.5 * u * dt * dt;
    v += u * dt;
    if (std::fmod(t, 0.01) < dt) {
      const LateralState s = bang_bang_state(t + dt, a);
      ASSERT_NEAR(s.p_m, p, 1e-5) << t;
      ASSERT_NEAR(s.v_mps, v, 1e-4) << t;
    }
  }
  EXPECT_NEAR(p, 0.75, 1e-5);
  // Minimum time: with |u| ≤ ū, rest to rest in T covers at most ū T² / 4, which is r at T = t_s.
  EXPECT_NEAR(a.accel_mps2 * bb.avoidance_time_s * bb.avoidance_time_s / 4.0, a.radius_m, 1e-12);
}

TEST(LatencyModel, ZeroLatencyGivesTheManoeuvreAlone) {
  const Agility a{50.0, 0.5};
  const double t_s = avoidance_time_s(a);
  EXPECT_DOUBLE_EQ(t_s, 0.2);
  EXPECT_DOUBLE_EQ(max_speed_mps({4.0, 0.0}, a), 4.0 / t_s);
  EXPECT_NEAR(max_latency_s(4.0, 4.0 / t_s, a), 0.0, 1e-15);
  // A latency longer than the time to contact is never safe: τ̄ < 0 past s / t_s.
  EXPECT_LT(max_latency_s(4.0, 1.01 * 4.0 / t_s, a), 0.0);
}

TEST(LatencyModel, InfiniteAgilityLeavesOnlyTheLatency) {
  const Agility a{kInf, 0.75};
  EXPECT_EQ(avoidance_time_s(a), 0.0);
  EXPECT_DOUBLE_EQ(max_speed_mps({6.0, 0.03}, a), 6.0 / 0.03);
  EXPECT_DOUBLE_EQ(max_latency_s(6.0, 100.0, a), 0.06);
  const LateralState jump = bang_bang_state(1e-9, a);
  EXPECT_EQ(jump.p_m, 0.75);
  EXPECT_EQ(jump.v_mps, 0.0);
  // Towards the limit v̄ rises to s / τ from below.
  double previous = 0.0;
  for (double u : {10.0, 100.0, 1e4, 1e8, 1e12}) {
    const double v = max_speed_mps({6.0, 0.03}, {u, 0.75});
    EXPECT_GT(v, previous);
    EXPECT_LT(v, 200.0);
    previous = v;
  }
  EXPECT_NEAR(previous, 200.0, 0.02);
}

TEST(LatencyModel, SpeedIsMonotoneInEveryParameter) {
  const Perception p0{4.0, 0.03};
  const Agility a0{25.0, 0.75};
  const double v0 = max_speed_mps(p0, a0);
  for (double k : {0.25, 0.5, 0.9, 1.1, 2.0, 4.0}) {
    const bool up = k > 1.0;
    EXPECT_EQ(max_speed_mps({p0.range_m * k, p0.latency_s}, a0) > v0, up) << k;   // more range: faster
    EXPECT_EQ(max_speed_mps({p0.range_m, p0.latency_s * k}, a0) < v0, up) << k;   // more latency: slower
    EXPECT_EQ(max_speed_mps(p0, {a0.accel_mps2 * k, a0.radius_m}) > v0, up) << k; // more agility: faster
    EXPECT_EQ(max_speed_mps(p0, {a0.accel_mps2, a0.radius_m * k}) < v0, up) << k; // wider obstacle: slower
  }
  // τ̄ falls with speed and rises with range and agility (Fig. C.3).
  for (double v = 1.0; v < 30.0; v += 1.0) {
    EXPECT_GT(max_latency_s(4.0, v, a0), max_latency_s(4.0, v + 1.0, a0));
    EXPECT_GT(max_latency_s(5.0, v, a0), max_latency_s(4.0, v, a0));
    EXPECT_GT(max_latency_s(4.0, v, {50.0, 0.75}), max_latency_s(4.0, v, a0));
  }
}

TEST(LatencyModel, ToleranceAndSpeedInvertEachOther) {
  for (double u : {10.0, 25.0, 50.0, 200.0}) {
    const Agility a{u, 0.75};
    for (double s : {2.0, 5.0, 8.0}) {
      for (double v = 0.5; v < s / avoidance_time_s(a); v *= 1.3) {
        const double tau = max_latency_s(s, v, a);
        ASSERT_GE(tau, 0.0);
        EXPECT_NEAR(max_speed_mps({s, tau}, a), v, 1e-12 * v) << s << " " << u;  // (C.9) of (C.8)
      }
      for (double tau : {0.0, 0.002, 0.017, 0.07, 0.3}) {
        const double v = max_speed_mps({s, tau}, a);
        EXPECT_NEAR(max_latency_s(s, v, a), tau, 1e-12);  // (C.8) of (C.9)
        EXPECT_TRUE(avoids({s, tau}, v * (1.0 - 1e-9), a));  // (C.7) holds up to v̄ and not beyond
        EXPECT_FALSE(avoids({s, tau}, v * (1.0 + 1e-9), a));
      }
    }
  }
}

TEST(LatencyModel, SensitivityMatchesFiniteDifferences) {
  // Fig. C.5's operating point; its r (0.5 m, as Figs. C.3–C.4) is what gives the quoted 10 m/s.
  const Perception p{2.5, 0.05};
  const Agility a{50.0, 0.5};
  const SpeedSensitivity sens = speed_sensitivity(p, a);
  EXPECT_NEAR(sens.speed_mps, 10.0, 1e-12);
  const auto fd = [&](SpeedParameter which, double x) {
    const double h = 1e-6;  // relative step for the central difference
    const double up = speed_change_pct(p, a, which, 100.0 * h), down = speed_change_pct(p, a, which, -100.0 * h);
    return (up - down) / 100.0 * sens.speed_mps / (2.0 * h * x);
  };
  EXPECT_NEAR(sens.d_range_per_s, fd(SpeedParameter::Range, p.range_m), 1e-6);
  EXPECT_NEAR(sens.d_latency_mps2, fd(SpeedParameter::Latency, p.latency_s), 1e-4);
  EXPECT_NEAR(sens.d_accel_s, fd(SpeedParameter::Accel, a.accel_mps2), 1e-7);
  EXPECT_NEAR(sens.d_radius_per_s, fd(SpeedParameter::Radius, a.radius_m), 1e-5);
  EXPECT_DOUBLE_EQ(sens.d_range_per_s, 4.0);        // 1 / D with D = 0.05 + 0.2
  EXPECT_DOUBLE_EQ(sens.d_latency_mps2, -40.0);     // −s / D²
  // Elasticities: the derivative times x / v̄.
  EXPECT_DOUBLE_EQ(sens.elasticity_range, 1.0);
  EXPECT_NEAR(sens.elasticity_latency, sens.d_latency_mps2 * p.latency_s / sens.speed_mps, 1e-12);
  EXPECT_NEAR(sens.elasticity_accel, sens.d_accel_s * a.accel_mps2 / sens.speed_mps, 1e-12);
  EXPECT_NEAR(sens.elasticity_radius, sens.d_radius_per_s * a.radius_m / sens.speed_mps, 1e-12);
  // Fig. C.5's ends: no range or no agility, no speed; no latency, s / t_s = 12.5 m/s (+25 %).
  EXPECT_NEAR(speed_change_pct(p, a, SpeedParameter::Range, -100.0), -100.0, 1e-12);
  EXPECT_NEAR(speed_change_pct(p, a, SpeedParameter::Accel, -100.0), -100.0, 1e-12);
  EXPECT_NEAR(speed_change_pct(p, a, SpeedParameter::Latency, -100.0), 25.0, 1e-12);
  EXPECT_NEAR(speed_change_pct(p, a, SpeedParameter::Range, 100.0), 100.0, 1e-12);  // v̄ ∝ s
  EXPECT_EQ(speed_change_pct(p, a, SpeedParameter::Latency, 0.0), 0.0);
  // As the thesis reads the figure: most sensitive to the range; latency and agility comparable.
  for (double pct : {-50.0, 50.0}) {
    EXPECT_GT(std::abs(speed_change_pct(p, a, SpeedParameter::Range, pct)),
              std::abs(speed_change_pct(p, a, SpeedParameter::Accel, pct)));
    EXPECT_GT(std::abs(speed_change_pct(p, a, SpeedParameter::Range, pct)),
              std::abs(speed_change_pct(p, a, SpeedParameter::Latency, pct)));
  }
}

TEST(LatencyModel, EventApproachMovesTheEdgeByTheShift) {
  const EventCamera cam{305.0, 0.5, 1.0};
  for (double d : {0.5, 2.0, 5.0, 8.0, 20.0}) {
    const double dd = event_approach_m(d, cam);
    ASSERT_GT(dd, 0.0);
    ASSERT_LT(dd, d);
    // (C.12) u = f r_o / d before and after the approach: the edge moved by Δu (C.13).
    EXPECT_NEAR(cam.focal_px * cam.obstacle_radius_m / (d - dd) - cam.focal_px * cam.obstacle_radius_m / d,
                cam.event_shift_px, 1e-9);
    EXPECT_DOUBLE_EQ(event_latency_s(d, 10.0, cam), dd / 10.0);  // C.14
  }
  // Later from further away, sooner at speed, later for a larger Δu (Fig. C.10).
  EXPECT_GT(event_latency_s(8.0, 5.0, cam), event_latency_s(2.0, 5.0, cam));
  EXPECT_LT(event_latency_s(8.0, 20.0, cam), event_latency_s(8.0, 5.0, cam));
  EXPECT_GT(event_latency_s(8.0, 5.0, {305.0, 0.5, 5.0}), event_latency_s(8.0, 5.0, cam));
}

TEST(LatencyModel, EventJointSolveSatisfiesBothEquations) {
  const EventCamera cam{305.0, 0.5, 1.0};
  for (double u : {10.0, 25.0, 50.0, 200.0}) {
    const Agility a{u, 0.75};
    for (double s : {2.0, 5.0, 8.0}) {
      for (double tau_p : {0.0, 0.005}) {
        const EventSpeed e = event_max_speed(s, a, cam, tau_p);
        ASSERT_TRUE(e.feasible);
        // (C.14) at d = s and the solved speed, plus the processing latency ...
        EXPECT_NEAR(e.latency_s, event_latency_s(s, e.speed_mps, cam) + tau_p, 1e-15);
        // ... is the latency (C.9) allows at that speed: s / v − τ = t_s.
        EXPECT_NEAR(max_speed_mps({s, e.latency_s}, a), e.speed_mps, 1e-11 * e.speed_mps);
        EXPECT_NEAR(max_latency_s(s, e.speed_mps, a), e.latency_s, 1e-12);
        // The closed form with d = s: v = (s − Δd(s)) / (t_s + τ_p).
        EXPECT_NEAR(e.speed_mps, (s - event_approach_m(s, cam)) / (avoidance_time_s(a) + tau_p),
                    1e-12 * e.speed_mps);
        EXPECT_DOUBLE_EQ(e.approach_m, event_approach_m(s, cam));
        EXPECT_DOUBLE_EQ(e.time_to_contact_s, s / e.speed_mps);
      }
    }
  }
  // A camera whose edge never moves enough (f r_o = 0: Δd = d) cannot see in time at any speed.
  const EventSpeed blind = event_max_speed(2.0, {25.0, 0.75}, {0.0, 0.5, 1.0});
  EXPECT_FALSE(blind.feasible);
  EXPECT_EQ(blind.speed_mps, 0.0);
}

TEST(LatencyModel, RootFinderReducesToTheClosedForms) {
  const Agility a{25.0, 0.75};
  // A constant latency: (C.9) itself.
  EXPECT_NEAR(solve_max_speed_mps(4.0, a, [](double) { return 0.033; }), max_speed_mps({4.0, 0.033}, a), 1e-12);
  EXPECT_NEAR(solve_max_speed_mps(4.0, a, [](double) { return 0.0; }), 4.0 / avoidance_time_s(a), 1e-12);
  // Nothing bounds the speed: infinite agility and no latency.
  EXPECT_EQ(solve_max_speed_mps(4.0, {kInf, 0.75}, [](double) { return 0.0; }), kInf);
  // Infinite agility, a constant latency: s / τ, bracketed from 1 m/s upwards.
  EXPECT_NEAR(solve_max_speed_mps(4.0, {kInf, 0.75}, [](double) { return 0.02; }), 200.0, 1e-10);
  // A latency longer than any time to contact allows: 0.
  EXPECT_EQ(solve_max_speed_mps(4.0, a, [](double v) { return 10.0 / v; }), 0.0);
  EXPECT_EQ(solve_max_speed_mps(0.0, a, [](double) { return 0.01; }), 0.0);
}

TEST(LatencyModel, SeveralObstaclesReduceToOne) {
  const Perception p{5.0, 0.02};
  const double u = 25.0;
  const double single = max_speed_mps(p, {u, 0.75});
  const std::vector<PathObstacle> one = {{30.0, 0.75}};
  PathSpeed ps = max_speed_through(one, p, u);
  EXPECT_DOUBLE_EQ(ps.speed_mps, single);
  EXPECT_EQ(ps.limiting_index, 0);
  EXPECT_FALSE(ps.spacing_limited);
  // Spaced by more than the range, identical obstacles are each the single-obstacle case.
  const std::vector<PathObstacle> spaced = {{40.0, 0.75}, {10.0, 0.75}, {25.0, 0.75}};
  ps = max_speed_through(spaced, p, u);
  EXPECT_DOUBLE_EQ(ps.speed_mps, single);
  EXPECT_EQ(ps.limiting_index, 1);  // the nearest
  // Assumption (i): every obstacle is as large as the largest.
  const std::vector<PathObstacle> mixed = {{10.0, 0.5}, {25.0, 1.2}, {40.0, 0.3}};
  ps = max_speed_through(mixed, p, u);
  EXPECT_DOUBLE_EQ(ps.radius_m, 1.2);
  EXPECT_DOUBLE_EQ(ps.speed_mps, max_speed_mps(p, {u, 1.2}));
  // Assumption (ii): a gap shorter than v̄ t_s limits to gap / t_s, and names the obstacle after it.
  const double t_s = avoidance_time_s({u, 0.75});
  const std::vector<PathObstacle> tight = {{10.0, 0.75}, {10.0 + 0.5 * single * t_s, 0.75}, {30.0, 0.75}};
  ps = max_speed_through(tight, p, u);
  EXPECT_NEAR(ps.speed_mps, 0.5 * single, 1e-12);
  EXPECT_TRUE(ps.spacing_limited);
  EXPECT_EQ(ps.limiting_index, 1);
  // Two at one position are one avoidance.
  const std::vector<PathObstacle> twin = {{10.0, 0.75}, {10.0, 0.75}};
  EXPECT_DOUBLE_EQ(max_speed_through(twin, p, u).speed_mps, single);
  EXPECT_EQ(max_speed_through({}, p, u).speed_mps, kInf);
  // The closed form is the obstacle-by-obstacle evaluation's boundary, in any order of the input.
  for (const auto* set : {&one, &spaced, &mixed, &tight, &twin}) {
    const double v = max_speed_through(*set, p, u).speed_mps;
    EXPECT_TRUE(avoids_all(*set, p, u, v * (1.0 - 1e-9)));
    EXPECT_FALSE(avoids_all(*set, p, u, v * (1.0 + 1e-9)));
    std::vector<PathObstacle> reversed(set->rbegin(), set->rend());
    EXPECT_DOUBLE_EQ(max_speed_through(reversed, p, u).speed_mps, v);
  }
}

TEST(LatencyModel, SensingRangesInvertTheirDefinitions) {
  const ImageGeometry vga{90.0 * std::numbers::pi / 180.0, 640.0};
  const double theta = vga.fov_rad / vga.resolution_px;
  for (double n : {5.0, 32.0, 64.0}) {
    const double s = mono_sensing_range_m(0.5, n, vga);
    // At s_M the obstacle spans φ = 2 atan(r_o / 2s) = N θ (C.9.1).
    EXPECT_NEAR(2.0 * std::atan(0.5 / (2.0 * s)), n * theta, 1e-12);
  }
  EXPECT_GT(mono_sensing_range_m(0.5, 10.0, vga), mono_sensing_range_m(0.5, 20.0, vga));
  EXPECT_GT(mono_sensing_range_m(0.5, 10.0, {vga.fov_rad, 1280.0}), mono_sensing_range_m(0.5, 10.0, vga));
  // Sec. C.11.1: N = 10 Δu; a VGA event camera sees a 0.5 m obstacle at about 20 m over 90°.
  EXPECT_DOUBLE_EQ(event_sensing_range_m(0.5, 1.0, vga), mono_sensing_range_m(0.5, 10.0, vga));
  EXPECT_NEAR(event_sensing_range_m(0.5, 1.0, vga), 20.4, 0.05);
  // (C.11): at s_S the depth error s² ε_P / (b f) is k of the depth.
  const StereoRig rig{400.0, 0.10, 1.0};
  for (double k : {0.05, 0.2}) {
    const double s = stereo_sensing_range_m(rig, k);
    EXPECT_NEAR(s * s * rig.disparity_error_px / (rig.baseline_m * rig.focal_px) / s, k, 1e-12);
  }
  // Sec. C.4.1's stereo bounds, 2 m and 8 m for b = 0.1 m at 5 % and 20 % (Fig. C.8's levels), are
  // these with f = 400 px.
  EXPECT_DOUBLE_EQ(stereo_sensing_range_m(rig, 0.05), 2.0);
  EXPECT_DOUBLE_EQ(stereo_sensing_range_m(rig, 0.20), 8.0);
}

TEST(LatencyModel, FrameCameraLatencyBounds) {
  // Sec. C.4.2's camera: 50 Hz, 5 ms exposure, 0.4 ms USB 3.0 transfer, two frames.
  const LatencyBounds mono = mono_latency_bounds({0.020, 0.005, 0.0004, 2});
  EXPECT_NEAR(mono.lower_s, 0.0254, 1e-15);
  EXPECT_NEAR(mono.upper_s, 0.040, 1e-15);
  const LatencyBounds three = mono_latency_bounds({0.020, 0.005, 0.0004, 3});
  EXPECT_NEAR(three.lower_s - mono.lower_s, 0.020, 1e-15);  // one more frame period each
  EXPECT_NEAR(three.upper_s - mono.upper_s, 0.020, 1e-15);
  const LatencyBounds stereo = stereo_latency_bounds(60.0, 0.070);  // R200, Bumblebee XB3
  EXPECT_DOUBLE_EQ(stereo.lower_s, 1.0 / 60.0);
  EXPECT_DOUBLE_EQ(stereo.upper_s, 0.070);
}

}  // namespace
}  // namespace swiftlet::analysis
