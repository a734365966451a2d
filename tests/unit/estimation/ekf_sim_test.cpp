// SPDX-License-Identifier: Apache-2.0
// EKF on simulated data: 1 kHz IMU with white noise and constant biases synthesized from an
// analytic trajectory, 30 Hz noisy poses delivered 20 ms late. Checks accuracy, bias
// convergence, NEES consistency, and that a delayed update equals the in-order update.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <functional>
#include <iostream>
#include <random>
#include <vector>

#include "core/msg/gravity.hpp"
#include "core/msg/time.hpp"
#include "pipelines/estimation/ekf.hpp"
#include "pipelines/estimation/so3.hpp"
#include "sim_trajectory.hpp"

namespace swiftlet::estimation {
namespace {

using test::TruthSample;
using test::truth_at;

constexpr int64_t kImuPeriod_ns = 1'000'000;    // 1 kHz
constexpr int64_t kPosePeriod_ns = 33'000'000;  // ~30 Hz, on IMU stamps (synchronized camera)
constexpr int64_t kDelay_ns = 20'000'000;

const Eigen::Vector3d kTrueBa(0.15, -0.10, 0.20);
const Eigen::Vector3d kTrueBg(0.010, -0.020, 0.015);

struct SimData {
  std::vector<msg::ImuSample> imu;
  std::vector<TruthSample> truth;  // at each IMU stamp
  std::vector<msg::PoseMeasurement> poses;
};

EkfParams sim_params() {
  EkfParams p;  // defaults: noise densities equal to the simulated ones below
  p.init_sigma_ba = 0.3;
  p.init_sigma_bg = 0.05;
  return p;
}

SimData make_sim(double duration_s, double poses_until_s, uint32_t seed) {
  const EkfParams p = sim_params();
  std::mt19937 rng(seed);
  std::normal_distribution<double> n01(0.0, 1.0);
  auto noise3 = [&](double sigma) { return Eigen::Vector3d(sigma * n01(rng), sigma * n01(rng),
                                                           sigma * n01(rng)); };
  const double dt = ns_to_s(kImuPeriod_ns);
  // A white-noise density sigma_c sampled at rate 1/dt has per-sample std sigma_c / sqrt(dt).
  const double sa = p.sigma_acc_noise / std::sqrt(dt);
  const double sg = p.sigma_gyro_noise / std::sqrt(dt);
  const double sigma_p = 0.01, sigma_q = 0.01;
  const Eigen::Vector3d g_W = gravity_W();
  SimData d;
  const auto n = s_to_ns(duration_s) / kImuPeriod_ns;
  for (int64_t i = 0; i <= n; ++i) {
    const int64_t stamp = i * kImuPeriod_ns;
    const TruthSample s = truth_at(ns_to_s(stamp));
    d.truth.push_back(s);
    msg::ImuSample imu;
    imu.header.stamp_ns = stamp;
    imu.header.seq = static_cast<uint64_t>(i);
    imu.f_B = s.q_WB.conjugate() * (s.a_WB - g_W) + kTrueBa + noise3(sa);
    imu.omega_B = s.omega_B + kTrueBg + noise3(sg);
    d.imu.push_back(imu);
    if (stamp % kPosePeriod_ns == 0 && ns_to_s(stamp) <= poses_until_s) {
      msg::PoseMeasurement z;
      z.header.stamp_ns = stamp;
      z.p_WB = s.p_WB + noise3(sigma_p);
      z.q_WB = (s.q_WB * exp_quat(noise3(sigma_q))).normalized();
      z.sigma_p_m = sigma_p;
      z.sigma_q_rad = sigma_q;
      z.has_attitude = true;
      d.poses.push_back(z);
    }
  }
  return d;
}

// Feeds IMU in order; a pose is handed over once the newest IMU stamp reaches
// capture + delay, as a late-arriving measurement would be.
std::vector<UpdateStatus> run(Ekf& ekf, const SimData& d, int64_t delay_ns,
                              const std::function<void(size_t)>& after_step) {
  std::vector<UpdateStatus> statuses;
  size_t m = 0;
  for (size_t i = 0; i < d.imu.size(); ++i) {
    ekf.propagate(d.imu[i]);
    while (m < d.poses.size() && d.poses[m].header.stamp_ns + delay_ns <= d.imu[i].header.stamp_ns) {
      statuses.push_back(ekf.update_pose(d.poses[m]));
      ++m;
    }
    if (after_step) after_step(i);
  }
  return statuses;
}

TEST(EkfSim, TrajectoryGeneratorIsSelfConsistent) {
  // The test's own truth must be right, or every other check here is meaningless.
  const double h = 1e-5;
  for (double t : {0.3, 2.0, 7.7}) {
    const TruthSample s0 = truth_at(t - h), s = truth_at(t), s1 = truth_at(t + h);
    EXPECT_LT(((s1.p_WB - s0.p_WB) / (2 * h) - s.v_WB).norm(), 1e-6);
    EXPECT_LT(((s1.v_WB - s0.v_WB) / (2 * h) - s.a_WB).norm(), 1e-6);
    const Eigen::Vector3d omega_fd = log_quat(s0.q_WB.conjugate() * s1.q_WB) / (2 * h);
    EXPECT_LT((omega_fd - s.omega_B).norm(), 1e-6);
  }
}

TEST(EkfSim, DelayedPosesTrackTrajectoryAndBiasesConsistently) {
  const SimData d = make_sim(20.0, 20.0, 42);
  Ekf ekf;
  ekf.init(sim_params());
  double sum_p2 = 0, sum_v2 = 0, sum_th2 = 0, nees_p = 0, nees_th = 0;
  int n = 0;
  const auto statuses = run(ekf, d, kDelay_ns, [&](size_t i) {
    if (d.imu[i].header.stamp_ns < 3'000'000'000) return;  // initial convergence
    const msg::StateEstimate x = ekf.estimate();
    const TruthSample& s = d.truth[i];
    const Eigen::Vector3d e_p = s.p_WB - x.p_WB;
    const Eigen::Vector3d e_th = log_quat(x.q_WB.conjugate() * s.q_WB);  // local error
    const Ekf::Cov& P = ekf.covariance();
    sum_p2 += e_p.squaredNorm();
    sum_v2 += (s.v_WB - x.v_WB).squaredNorm();
    sum_th2 += e_th.squaredNorm();
    nees_p += e_p.dot(P.block<3, 3>(0, 0).ldlt().solve(e_p));
    nees_th += e_th.dot(P.block<3, 3>(6, 6).ldlt().solve(e_th));
    ++n;
  });
  ASSERT_GT(n, 10000);
  ASSERT_FALSE(statuses.empty());
  EXPECT_EQ(statuses.front(), UpdateStatus::Initialized);
  for (size_t k = 1; k < statuses.size(); ++k) ASSERT_EQ(statuses[k], UpdateStatus::Applied) << k;
  const double rms_p = std::sqrt(sum_p2 / n), rms_v = std::sqrt(sum_v2 / n);
  const double rms_th = std::sqrt(sum_th2 / n);
  nees_p /= n;
  nees_th /= n;
  const msg::StateEstimate x = ekf.estimate();
  const double e_ba = (x.b_a - kTrueBa).norm(), e_bg = (x.b_g - kTrueBg).norm();
  std::cout << "sim: rms p " << rms_p << " m, v " << rms_v << " m/s, theta " << rms_th
            << " rad; NEES p " << nees_p << ", theta " << nees_th << "; |e_ba| " << e_ba
            << ", |e_bg| " << e_bg << "\n";
  EXPECT_LT(rms_p, 0.012);  // measurement noise is 1 cm per axis (1.7 cm in norm)
  EXPECT_LT(rms_v, 0.05);
  EXPECT_LT(rms_th, 0.01);
  EXPECT_LT(e_ba, 0.3 * kTrueBa.norm());
  EXPECT_LT(e_bg, 0.1 * kTrueBg.norm());
  // Average NEES of a consistent filter is the dof (3); allow a factor 3 either way.
  EXPECT_GT(nees_p, 1.0);
  EXPECT_LT(nees_p, 9.0);
  EXPECT_GT(nees_th, 1.0);
  EXPECT_LT(nees_th, 9.0);
  EXPECT_EQ(ekf.counters().applied, statuses.size() - 1);
  EXPECT_EQ(ekf.counters().propagated, d.imu.size());
}

TEST(EkfSim, DelayedUpdateEqualsInOrderUpdate) {
  // The last pose is captured 0.2 s before the end, so both filters have used all poses.
  const SimData d = make_sim(3.0, 2.8, 7);
  Ekf in_order, delayed;
  in_order.init(sim_params());
  delayed.init(sim_params());
  const auto s0 = run(in_order, d, 0, nullptr);
  const auto s1 = run(delayed, d, kDelay_ns, nullptr);
  ASSERT_EQ(s0, s1);
  ASSERT_GT(s0.size(), 80u);
  const msg::StateEstimate a = in_order.estimate(), b = delayed.estimate();
  EXPECT_EQ(a.header.stamp_ns, b.header.stamp_ns);
  EXPECT_LT((a.p_WB - b.p_WB).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT((a.v_WB - b.v_WB).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT(a.q_WB.angularDistance(b.q_WB), 1e-9);
  EXPECT_LT((a.b_a - b.b_a).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT((a.b_g - b.b_g).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT((in_order.covariance() - delayed.covariance()).cwiseAbs().maxCoeff(), 1e-12);
  // The comparison has teeth: applying the late poses at the newest state instead (stamps
  // moved to their arrival time, no rollback) ends far from the in-order result.
  SimData naive_data = d;
  for (auto& z : naive_data.poses) z.header.stamp_ns += kDelay_ns;
  Ekf naive;
  naive.init(sim_params());
  run(naive, naive_data, 0, nullptr);
  EXPECT_GT((naive.estimate().p_WB - a.p_WB).norm(), 1e-4);
}

}  // namespace
}  // namespace swiftlet::estimation
