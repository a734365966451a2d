// SPDX-License-Identifier: Apache-2.0
// The latency-aware speed governor (pipelines/mission/speed_governor.hpp): the window's quantile,
// the cap (1 - margin) v̄ of (C.9) against the latency model, a latency change followed within one
// window, and the dodge mission's governed fly-to-goal slowing down when the latency grows.
#include <gtest/gtest.h>

#include <cmath>

#include "core/msg/reference_sampling.hpp"
#include "core/msg/time.hpp"
#include "pipelines/analysis/latency_model.hpp"
#include "pipelines/mission/dodge_mission.hpp"
#include "pipelines/mission/speed_governor.hpp"

namespace swiftlet::mission {
namespace {

SpeedGovernorParams params() {
  SpeedGovernorParams p;
  p.enabled = true;
  p.window_s = 0.5;
  p.quantile = 0.99;
  p.sensor_latency_s = 0.001;
  p.range_m = 4.0;
  p.accel_mps2 = 15.0;
  p.radius_m = 0.35;
  p.margin = 0.2;
  return p;
}

double model_cap(const SpeedGovernorParams& p, double latency_s) {
  return (1.0 - p.margin) * analysis::max_speed_mps({.range_m = p.range_m, .latency_s = latency_s + p.sensor_latency_s},
                                                    {.accel_mps2 = p.accel_mps2, .radius_m = p.radius_m});
}

TEST(SpeedGovernor, CapsAtTheModelsSpeedForTheWindowsQuantile) {
  SpeedGovernor g(params());
  EXPECT_TRUE(std::isinf(g.update(0).cap_mps));  // nothing measured: no cap
  EXPECT_DOUBLE_EQ(g.limit(3.0), 3.0);
  // 1000 samples of 1 ms, ten of 30 ms: the p99 is 1 ms (rank 1000 of 1010); twenty: 30 ms.
  int64_t t = 0;
  for (int k = 0; k < 1000; ++k, t += 400'000) g.add(t, s_to_ns(0.001));
  for (int k = 0; k < 10; ++k, t += 400'000) g.add(t, s_to_ns(0.030));
  g.update(t);
  EXPECT_EQ(g.state().samples, 1010u);
  EXPECT_NEAR(g.state().latency_q_s, 0.001, 1e-12);
  EXPECT_NEAR(g.state().cap_mps, model_cap(params(), 0.001), 1e-9);
  for (int k = 0; k < 10; ++k, t += 400'000) g.add(t, s_to_ns(0.030));
  g.update(t);
  EXPECT_NEAR(g.state().latency_q_s, 0.030, 1e-12);
  EXPECT_NEAR(g.limit(100.0), model_cap(params(), 0.030), 1e-9);
  EXPECT_DOUBLE_EQ(g.limit(1.0), 1.0);  // below the cap: unchanged
  SpeedGovernorParams off = params();
  off.enabled = false;
  SpeedGovernor h(off);
  h.add(0, s_to_ns(1.0));
  h.update(0);
  EXPECT_DOUBLE_EQ(h.limit(100.0), 100.0);
}

// A step from 2 ms to 200 ms of latency at t = 5 s, samples at 1 kHz: the cap holds the old value
// until the new samples make up more than 1 % of the window, reaches the new one within one window,
// and goes back within one window after the step ends.
TEST(SpeedGovernor, FollowsALatencyChangeWithinOneWindow) {
  const SpeedGovernorParams p = params();
  SpeedGovernor g(p);
  const double before = model_cap(p, 0.002), during = model_cap(p, 0.200);
  double t_reached = -1.0, t_back = -1.0;
  for (int64_t k = 0; k <= 12'000; ++k) {
    const int64_t t = k * kNsPerMs;
    const double ts = ns_to_s(t);
    const double latency = ts >= 5.0 && ts < 8.0 ? 0.200 : 0.002;
    g.add(t, s_to_ns(latency));
    if (k % 20 != 0) continue;  // the mission's 50 Hz
    const double cap = g.update(t).cap_mps;
    if (ts > 1.0 && ts < 5.0) {
      EXPECT_NEAR(cap, before, 1e-9) << ts;
    }
    if (ts >= 5.0 && ts < 5.003) {
      EXPECT_NEAR(cap, before, 1e-9) << ts;  // one new sample of 500 is under 1 %
    }
    if (t_reached < 0.0 && std::abs(cap - during) < 1e-9) t_reached = ts;
    if (ts >= 8.0 && t_back < 0.0 && std::abs(cap - before) < 1e-9) t_back = ts;
  }
  EXPECT_GT(t_reached, 5.0);
  EXPECT_LE(t_reached, 5.0 + p.window_s);
  EXPECT_GT(t_back, 8.0);
  EXPECT_LE(t_back, 8.0 + p.window_s + 0.02);
  EXPECT_LT(during, 0.7 * before);
}

// The dodge mission's governed fly-to-goal with an ideal vehicle: it cruises at speed_mps while
// the latency is low and at the cap once the reports carry 300 ms; without the governor it never slows.
struct Cruise {
  double speed_before = 0.0, speed_after = 0.0;
  bool reached = false;
};

Cruise fly(bool governed) {
  DodgeMissionParams p;
  p.scenario = DodgeMissionParams::Scenario::FlyToGoal;
  p.speed_mps = 6.0;
  p.goal_offset_m = Eigen::Vector3d(40.0, 0.0, 0.0);
  p.governor = params();
  p.governor.enabled = governed;
  DodgeMission m(p);
  msg::StateEstimate x;
  x.valid = true;
  Cruise c;
  for (int64_t t = 0; t < s_to_ns(20.0) && !c.reached; t += 20 * kNsPerMs) {
    const double ts = ns_to_s(t);
    // Twenty reports per step, as the avoidance sends at ~1 kHz.
    std::array<msg::AvoidanceStatus, 20> reports;
    for (size_t k = 0; k < reports.size(); ++k) {
      reports[k].header.stamp_ns = t - static_cast<int64_t>(k) * kNsPerMs;
      reports[k].perception_latency_ns = s_to_ns(ts >= 7.0 ? 0.3 : 0.002);
    }
    const auto out = m.step({.estimate = x, .avoidance = reports}, t);
    if (out.reference.armed) {
      const msg::ReferenceState r = msg::sample(out.reference, t + 20 * kNsPerMs);
      x.p_WB = r.p_W;
      x.v_WB = r.v_W;
      if (ts > 6.5 && ts < 7.0) c.speed_before = r.v_W.norm();
      if (ts > 7.0 + p.governor.window_s + 0.5 && ts < 9.0) c.speed_after = r.v_W.norm();
    }
    c.reached = (x.p_WB - m.goal_W()).norm() < 1e-3 && out.mode == msg::MissionMode::Hover;
  }
  return c;
}

TEST(SpeedGovernor, TheGovernedFlyToGoalSlowsDownToTheCap) {
  const Cruise on = fly(true), off = fly(false);
  const double cap = model_cap(params(), 0.3);
  ASSERT_LT(cap, 0.9 * 6.0);
  EXPECT_NEAR(on.speed_before, 6.0, 0.05);
  EXPECT_NEAR(on.speed_after, cap, 0.05);
  EXPECT_TRUE(on.reached);
  EXPECT_NEAR(off.speed_after, 6.0, 0.05);  // the baseline: the latency changes nothing
  EXPECT_TRUE(off.reached);
}

}  // namespace
}  // namespace swiftlet::mission
