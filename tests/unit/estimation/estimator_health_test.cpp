// SPDX-License-Identifier: Apache-2.0
// The estimator health monitor (estimation::EstimatorHealthMonitor): Healthy while poses are
// applied, DeadReckoning without them or with a large covariance, Lost after lost_after_s of it,
// and a re-initialization request at the end of a rejection run (none with reinit off).
#include "pipelines/estimation/estimator_health.hpp"

#include <gtest/gtest.h>

#include "core/msg/time.hpp"

namespace swiftlet::estimation {
namespace {

using msg::EstimatorHealth;
constexpr int64_t kMs = 1'000'000;

msg::StateEstimate estimate(double sigma_p = 0.02) {
  msg::StateEstimate x;
  x.valid = true;
  x.sigma_p.setConstant(sigma_p);
  return x;
}

TEST(EstimatorHealth, HealthyWhilePosesAreApplied) {
  EstimatorHealthMonitor m;
  for (int64_t t = 0; t < 2000 * kMs; t += 33 * kMs) {
    EXPECT_FALSE(m.on_update(UpdateStatus::Applied, t));
    EXPECT_EQ(m.assess(estimate(), t + kMs), EstimatorHealth::Healthy);
  }
  EXPECT_EQ(m.counters().dead_reckoning_entries, 0u);
}

TEST(EstimatorHealth, DeadReckonsWithoutPosesThenIsLostAndRecovers) {
  EstimatorHealthParams p;
  EstimatorHealthMonitor m(p);
  m.on_update(UpdateStatus::Applied, 0);
  EXPECT_EQ(m.assess(estimate(), 100 * kMs), EstimatorHealth::Healthy);
  EXPECT_EQ(m.assess(estimate(), s_to_ns(p.pose_timeout_s) + kMs), EstimatorHealth::DeadReckoning);
  const int64_t dr_start = s_to_ns(p.pose_timeout_s) + kMs;
  EXPECT_EQ(m.assess(estimate(), dr_start + s_to_ns(p.lost_after_s) - kMs), EstimatorHealth::DeadReckoning);
  EXPECT_EQ(m.assess(estimate(), dr_start + s_to_ns(p.lost_after_s) + kMs), EstimatorHealth::Lost);
  const int64_t back = dr_start + s_to_ns(p.lost_after_s) + 100 * kMs;
  m.on_update(UpdateStatus::Applied, back);
  EXPECT_EQ(m.assess(estimate(), back + kMs), EstimatorHealth::Healthy);
  EXPECT_EQ(m.counters().dead_reckoning_entries, 1u);
  EXPECT_EQ(m.counters().lost_entries, 1u);
}

TEST(EstimatorHealth, ALargeCovarianceDegradesAndLoses) {
  EstimatorHealthParams p;
  EstimatorHealthMonitor m(p);
  m.on_update(UpdateStatus::Applied, 0);
  EXPECT_EQ(m.assess(estimate(0.5 * (p.degraded_sigma_p_m + p.lost_sigma_p_m)), kMs), EstimatorHealth::DeadReckoning);
  EXPECT_EQ(m.assess(estimate(2.0 * p.lost_sigma_p_m), 2 * kMs), EstimatorHealth::Lost);
}

TEST(EstimatorHealth, ARejectionRunAsksForOneReinitialization) {
  EstimatorHealthParams p;
  EstimatorHealthMonitor m(p);
  m.on_update(UpdateStatus::Applied, 0);
  int64_t t = 0;
  for (int i = 1; i < p.reinit_after_rejections; ++i) EXPECT_FALSE(m.on_update(UpdateStatus::Gated, t += 33 * kMs));
  // Late poses say nothing either way: they neither end nor extend the run.
  EXPECT_FALSE(m.on_update(UpdateStatus::TooOld, t += kMs));
  EXPECT_TRUE(m.on_update(UpdateStatus::Gated, t += 33 * kMs));
  m.on_reinitialized(t);
  EXPECT_FALSE(m.on_update(UpdateStatus::Gated, t += 33 * kMs));  // a new run starts at zero
  EXPECT_EQ(m.counters().rejection_runs, 1u);
  EXPECT_EQ(m.counters().reinitializations, 1u);
}

TEST(EstimatorHealth, AnAppliedPoseEndsTheRun) {
  EstimatorHealthParams p;
  EstimatorHealthMonitor m(p);
  for (int round = 0; round < 10; ++round) {
    for (int i = 1; i < p.reinit_after_rejections; ++i) EXPECT_FALSE(m.on_update(UpdateStatus::Gated, 0));
    EXPECT_FALSE(m.on_update(UpdateStatus::Applied, 0));
  }
  EXPECT_EQ(m.counters().rejection_runs, 0u);
}

TEST(EstimatorHealth, WithReinitOffTheRunIsCountedButNotActedOn) {
  EstimatorHealthParams p;
  p.reinit = false;
  EstimatorHealthMonitor m(p);
  for (int i = 0; i < 3 * p.reinit_after_rejections; ++i) EXPECT_FALSE(m.on_update(UpdateStatus::Gated, 0));
  EXPECT_EQ(m.counters().rejection_runs, 3u);
  EXPECT_EQ(m.counters().reinitializations, 0u);
}

TEST(EstimatorHealth, NothingToJudgeBeforeTheFirstPose) {
  EstimatorHealthMonitor m;
  msg::StateEstimate x;  // not valid
  EXPECT_EQ(m.assess(x, 5000 * kMs), EstimatorHealth::Lost);
  EXPECT_EQ(m.counters().lost_entries, 0u);
}

}  // namespace
}  // namespace swiftlet::estimation
