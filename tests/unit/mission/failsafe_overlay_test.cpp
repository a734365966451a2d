// SPDX-License-Identifier: Apache-2.0
// The Failsafe overlay (mission::FailsafeOverlay): passes the mission through while the estimate
// is sound, takes over in the air on a lost estimate (blind descent, pinned to the estimate,
// motors off at touch-down) or a deadline storm (hover in place, then land), never on the ground, and
// not at all when disabled.
#include "pipelines/mission/failsafe_overlay.hpp"

#include <gtest/gtest.h>

#include "core/msg/reference_sampling.hpp"

namespace swiftlet::mission {
namespace {

constexpr int64_t kStep = 20'000'000;

// Takes off after 10 steps (armed reference 1 m above the start), hovers for ever.
class HoverAfterTen final : public Mission {
 public:
  Output step(const Inputs&, int64_t) override {
    ++steps;
    Output o;
    o.reference.armed = steps > 10;
    o.reference.coeffs.col(0) = Eigen::Vector3d(0, 0, 1);
    o.mode = steps > 10 ? msg::MissionMode::Hover : msg::MissionMode::Idle;
    return o;
  }
  int steps = 0;
};

struct Overlay {
  HoverAfterTen* inner;
  FailsafeOverlay fs;
  msg::StateEstimate x;
  int64_t t = 0;
  explicit Overlay(const FailsafeParams& p = {}) : inner(new HoverAfterTen), fs(std::unique_ptr<Mission>(inner), p) {
    x.valid = true;
    x.p_WB = Eigen::Vector3d(0.3, -0.2, 0.0);
  }
  Mission::Output step(bool storm = false) {
    t += kStep;
    return fs.step({.estimate = x, .deadline_storm = storm}, t);
  }
};

TEST(FailsafeOverlay, PassesTheMissionThroughWhileTheEstimateIsSound) {
  Overlay o;
  for (int i = 0; i < 200; ++i) {
    o.x.health = i % 2 ? msg::EstimatorHealth::DeadReckoning : msg::EstimatorHealth::Healthy;
    const Mission::Output out = o.step();
    EXPECT_NE(out.mode, msg::MissionMode::Failsafe);
  }
  EXPECT_EQ(o.fs.engagements(), 0u);
  EXPECT_EQ(o.inner->steps, 200);
}

TEST(FailsafeOverlay, ALostEstimateOnTheGroundKeepsTheMissionsMotorsOff) {
  Overlay o;
  o.x.health = msg::EstimatorHealth::Lost;
  for (int i = 0; i < 5; ++i) EXPECT_FALSE(o.step().reference.armed);
  EXPECT_EQ(o.fs.phase(), FailsafeOverlay::Phase::Passing);
}

TEST(FailsafeOverlay, ALostEstimateInTheAirDescendsBlindAndStopsAtTouchDown) {
  FailsafeParams p;
  Overlay o(p);
  for (int i = 0; i < 20; ++i) o.step();
  o.x.p_WB = Eigen::Vector3d(1.0, 2.0, 1.0);
  o.x.v_WB = Eigen::Vector3d(0.0, 0.0, -p.blind_sink_mps);
  o.x.health = msg::EstimatorHealth::Lost;
  Mission::Output out = o.step();
  EXPECT_EQ(out.mode, msg::MissionMode::Failsafe);
  EXPECT_TRUE(out.mode_changed);
  EXPECT_EQ(o.fs.cause(), FailsafeOverlay::Cause::EstimateLost);
  EXPECT_EQ(o.fs.phase(), FailsafeOverlay::Phase::BlindDescent);
  // Pinned to the estimate, sinking: the controller's position error stays zero.
  for (int i = 0; i < 100; ++i) {
    o.x.p_WB.z() -= p.blind_sink_mps * 0.02;
    out = o.step();
    ASSERT_TRUE(out.reference.armed);
    EXPECT_FALSE(out.mode_changed);
    const msg::ReferenceState r = msg::sample(out.reference, o.t);
    EXPECT_NEAR((r.p_W - o.x.p_WB).norm(), 0.0, 1e-9);
    EXPECT_NEAR(r.v_W.z(), -p.blind_sink_mps, 1e-9);
  }
  o.x.v_WB.setZero();  // on the ground: the IMU sees the vehicle stop
  bool landed = false;
  for (int i = 0; i < 50 && !landed; ++i) landed = o.step().done;
  EXPECT_TRUE(landed);
  EXPECT_EQ(o.fs.phase(), FailsafeOverlay::Phase::Landed);
  EXPECT_FALSE(o.step().reference.armed);
  EXPECT_EQ(o.fs.engagements(), 1u);
}

TEST(FailsafeOverlay, ADeadlineStormHoversInPlaceThenLandsAtTheTakeOffHeight) {
  FailsafeParams p;
  p.hold_s = 1.0;
  Overlay o(p);
  for (int i = 0; i < 20; ++i) o.step();
  o.x.p_WB = Eigen::Vector3d(1.0, 2.0, 1.0);
  Mission::Output out = o.step(true);
  EXPECT_EQ(out.mode, msg::MissionMode::Failsafe);
  EXPECT_EQ(o.fs.phase(), FailsafeOverlay::Phase::Holding);
  EXPECT_EQ(o.fs.cause(), FailsafeOverlay::Cause::DeadlineStorm);
  for (int i = 0; i < 49; ++i) {  // hold_s: 50 steps
    out = o.step();
    EXPECT_NEAR((msg::sample(out.reference, o.t).p_W - Eigen::Vector3d(1.0, 2.0, 1.0)).norm(), 0.0, 1e-9);
  }
  out = o.step();
  EXPECT_EQ(o.fs.phase(), FailsafeOverlay::Phase::Landing);
  // The min-jerk descent ends just above the take-off height (0: the estimate on the ground).
  const msg::ReferenceState end = msg::sample(out.reference, o.t + 10'000'000'000);
  EXPECT_NEAR(end.p_W.z(), p.land.land_approach_height_m, 1e-6);
  EXPECT_NEAR(end.p_W.x(), 1.0, 1e-9);
}

TEST(FailsafeOverlay, ALossWhileHoldingTurnsIntoABlindDescent) {
  Overlay o;
  for (int i = 0; i < 20; ++i) o.step();
  o.step(true);
  o.x.health = msg::EstimatorHealth::Lost;
  o.step();
  EXPECT_EQ(o.fs.phase(), FailsafeOverlay::Phase::BlindDescent);
  EXPECT_EQ(o.fs.cause(), FailsafeOverlay::Cause::EstimateLost);
  EXPECT_EQ(o.fs.engagements(), 1u);
}

TEST(FailsafeOverlay, DisabledItNeverTakesOver) {
  FailsafeParams p;
  p.enabled = false;
  Overlay o(p);
  for (int i = 0; i < 20; ++i) o.step();
  o.x.health = msg::EstimatorHealth::Lost;
  for (int i = 0; i < 20; ++i) EXPECT_EQ(o.step(true).mode, msg::MissionMode::Hover);
  EXPECT_EQ(o.fs.engagements(), 0u);
}

}  // namespace
}  // namespace swiftlet::mission
