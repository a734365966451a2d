// SPDX-License-Identifier: Apache-2.0
// EKF bookkeeping: initialization paths, rejection of too old / future / outlier / out-of-order
// measurements, IMU stamp guards, and the Params protocol.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "core/msg/gravity.hpp"
#include "pipelines/estimation/ekf.hpp"

namespace swiftlet::estimation {
namespace {

constexpr int64_t kMs = 1'000'000;

msg::ImuSample rest_imu(int64_t stamp_ns) {
  msg::ImuSample imu;
  imu.header.stamp_ns = stamp_ns;
  imu.f_B = Eigen::Vector3d(0.0, 0.0, kGravity_mps2);
  return imu;
}

msg::PoseMeasurement pose_at(int64_t stamp_ns, const Eigen::Vector3d& p_WB) {
  msg::PoseMeasurement z;
  z.header.stamp_ns = stamp_ns;
  z.p_WB = p_WB;
  return z;
}

// A filter at rest at the origin, reset at t = 0 and propagated at 1 kHz up to t_end_ms.
Ekf rest_filter(int t_end_ms, const EkfParams& params = EkfParams{}) {
  Ekf ekf;
  ekf.init(params);
  ekf.reset(msg::StateEstimate{}, 0);
  for (int k = 1; k <= t_end_ms; ++k) ekf.propagate(rest_imu(k * kMs));
  return ekf;
}

void expect_same_state(const msg::StateEstimate& a, const msg::StateEstimate& b) {
  EXPECT_EQ(a.p_WB, b.p_WB);
  EXPECT_EQ(a.v_WB, b.v_WB);
  EXPECT_EQ(a.q_WB.coeffs(), b.q_WB.coeffs());
  EXPECT_EQ(a.b_a, b.b_a);
  EXPECT_EQ(a.b_g, b.b_g);
}

TEST(EkfRejection, InvalidUntilFirstPoseThenInitializedFromIt) {
  Ekf ekf;
  ekf.init(EkfParams{});
  for (int k = 0; k < 50; ++k) ekf.propagate(rest_imu(k * kMs));
  EXPECT_FALSE(ekf.initialized());
  EXPECT_FALSE(ekf.estimate().valid);
  msg::PoseMeasurement z = pose_at(30 * kMs, Eigen::Vector3d(1.0, 2.0, 3.0));
  z.q_WB = Eigen::Quaterniond(Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()));
  EXPECT_EQ(ekf.update_pose(z), UpdateStatus::Initialized);
  EXPECT_TRUE(ekf.initialized());
  const msg::StateEstimate x = ekf.estimate();
  EXPECT_TRUE(x.valid);
  EXPECT_EQ(x.header.stamp_ns, 49 * kMs);
  // Re-propagated 19 ms at rest: still where the pose put it.
  EXPECT_LT((x.p_WB - z.p_WB).norm(), 1e-9);
  EXPECT_LT(x.v_WB.norm(), 1e-9);
  EXPECT_LT(x.q_WB.angularDistance(z.q_WB), 1e-12);
  EXPECT_NEAR(x.sigma_p.x(), EkfParams{}.init_sigma_p_m, 0.02);
  EXPECT_EQ(ekf.counters().applied, 0u);
}

TEST(EkfRejection, PositionOnlyInitIsLevelWithZeroYaw) {
  Ekf ekf;
  ekf.init(EkfParams{});
  msg::PoseMeasurement z = pose_at(0, Eigen::Vector3d(0.5, 0.0, 1.0));
  z.q_WB = Eigen::Quaterniond(Eigen::AngleAxisd(1.0, Eigen::Vector3d::UnitX()));
  z.has_attitude = false;
  EXPECT_EQ(ekf.update_pose(z), UpdateStatus::Initialized);
  EXPECT_LT(ekf.estimate().q_WB.angularDistance(Eigen::Quaterniond::Identity()), 1e-15);
  EXPECT_EQ(ekf.estimate().p_WB, z.p_WB);
}

TEST(EkfRejection, OlderThanBufferOrMaxDelayIsTooOld) {
  Ekf ekf = rest_filter(600);  // 512-sample buffer now holds t = 89..600 ms
  EXPECT_EQ(ekf.update_pose(pose_at(50 * kMs, Eigen::Vector3d::Zero())), UpdateStatus::TooOld);
  // Inside the buffer but older than max_delay_s = 0.25 s.
  EXPECT_EQ(ekf.update_pose(pose_at(300 * kMs, Eigen::Vector3d::Zero())), UpdateStatus::TooOld);
  EXPECT_EQ(ekf.counters().too_old, 2u);
  EXPECT_EQ(ekf.update_pose(pose_at(400 * kMs, Eigen::Vector3d::Zero())), UpdateStatus::Applied);
  // Behind the last applied update: re-propagation would drop that update, so rejected.
  EXPECT_EQ(ekf.update_pose(pose_at(390 * kMs, Eigen::Vector3d::Zero())), UpdateStatus::TooOld);
  EXPECT_EQ(ekf.update_pose(pose_at(400 * kMs, Eigen::Vector3d::Zero())), UpdateStatus::Applied);
  EXPECT_EQ(ekf.counters().too_old, 3u);
  EXPECT_EQ(ekf.counters().applied, 2u);
}

TEST(EkfRejection, FutureIsRejected) {
  Ekf ekf = rest_filter(100);
  const msg::StateEstimate before = ekf.estimate();
  EXPECT_EQ(ekf.update_pose(pose_at(101 * kMs, Eigen::Vector3d::Zero())),
            UpdateStatus::FromFuture);
  EXPECT_EQ(ekf.counters().future, 1u);
  expect_same_state(before, ekf.estimate());
  EXPECT_EQ(ekf.update_pose(pose_at(100 * kMs, Eigen::Vector3d::Zero())), UpdateStatus::Applied);
}

TEST(EkfRejection, OutlierIsGatedAndLeavesStateUnchanged) {
  Ekf ekf = rest_filter(300);
  for (int k = 0; k < 5; ++k) {
    ASSERT_EQ(ekf.update_pose(pose_at((100 + 33 * k) * kMs, Eigen::Vector3d::Zero())),
              UpdateStatus::Applied);
  }
  const msg::StateEstimate before = ekf.estimate();
  const Ekf::Cov P_before = ekf.covariance();
  EXPECT_EQ(ekf.update_pose(pose_at(280 * kMs, Eigen::Vector3d(5.0, 0.0, 0.0))),
            UpdateStatus::Gated);
  EXPECT_EQ(ekf.counters().gated, 1u);
  expect_same_state(before, ekf.estimate());
  EXPECT_EQ(P_before, ekf.covariance());
  // A small offset at the same stamp passes the gate and moves the state.
  EXPECT_EQ(ekf.update_pose(pose_at(280 * kMs, Eigen::Vector3d(0.01, 0.0, 0.0))),
            UpdateStatus::Applied);
  EXPECT_GT(ekf.estimate().p_WB.x(), 1e-3);
  // Non-finite input is gated too.
  EXPECT_EQ(ekf.update_pose(pose_at(290 * kMs, Eigen::Vector3d(NAN, 0.0, 0.0))),
            UpdateStatus::Gated);
}

TEST(EkfRejection, ImuStampGuards) {
  Ekf ekf = rest_filter(10);
  EXPECT_EQ(ekf.counters().propagated, 10u);
  ekf.propagate(rest_imu(10 * kMs));  // duplicate stamp: ignored
  ekf.propagate(rest_imu(5 * kMs));   // going back in time: ignored
  EXPECT_EQ(ekf.counters().propagated, 10u);
  EXPECT_EQ(ekf.estimate().header.stamp_ns, 10 * kMs);
  // A 0.5 s gap with a wild sample: held, not integrated.
  msg::ImuSample wild = rest_imu(510 * kMs);
  wild.f_B = Eigen::Vector3d(50.0, 0.0, kGravity_mps2);
  const Ekf::Cov P_before = ekf.covariance();
  ekf.propagate(wild);
  EXPECT_EQ(ekf.estimate().header.stamp_ns, 510 * kMs);
  EXPECT_LT(ekf.estimate().v_WB.norm(), 1e-12);
  EXPECT_EQ(P_before, ekf.covariance());
  // Normal integration resumes with the next interval.
  ekf.propagate(rest_imu(511 * kMs));
  EXPECT_NEAR(ekf.estimate().v_WB.x(), 0.5 * 50.0 * 1e-3, 1e-9);
}

TEST(EkfRejection, CovarianceGrowsAtRestAndShrinksWithUpdates) {
  Ekf ekf = rest_filter(200);
  const double var_v0 = EkfParams{}.init_sigma_v_mps * EkfParams{}.init_sigma_v_mps;
  EXPECT_GT(ekf.covariance()(0, 0), 0.01);
  // v_z grows only by noise; v_x, v_y also by the attitude uncertainty tilting gravity.
  EXPECT_NEAR(ekf.covariance()(5, 5), var_v0, 0.01 * var_v0);
  EXPECT_GT(ekf.covariance()(3, 3), 1.02 * var_v0);
  EXPECT_EQ(ekf.update_pose(pose_at(190 * kMs, Eigen::Vector3d::Zero())), UpdateStatus::Applied);
  EXPECT_LT(ekf.covariance()(0, 0), 1e-3);
  const Ekf::Cov& P = ekf.covariance();
  EXPECT_LT((P - P.transpose()).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_GT(P.ldlt().vectorD().minCoeff(), 0.0);
}

struct CountingVisitor {
  std::vector<std::string> names;
  template <class T> void num(const char* name, T&, double lo, double hi, const char*) {
    names.emplace_back(name);
    EXPECT_LT(lo, hi) << name;
  }
};

TEST(EkfRejection, ParamsVisitNamesEveryField) {
  EkfParams p;
  CountingVisitor v;
  p.visit(v);
  EXPECT_EQ(v.names.size(), 12u);
  EXPECT_EQ(v.names.front(), "sigma_acc_noise");
  EXPECT_EQ(v.names.back(), "buffer_len");
}

}  // namespace
}  // namespace swiftlet::estimation
