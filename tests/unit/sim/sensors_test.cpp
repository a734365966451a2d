// SPDX-License-Identifier: Apache-2.0
// ImuModel and PoseSensor: rest reading, noise statistics against the configured densities,
// bias random walk, determinism; pose capture rate, latency, noise.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include <Eigen/Geometry>

#include "core/msg/gravity.hpp"
#include "core/msg/time.hpp"
#include "sim/imu_model.hpp"
#include "sim/pose_sensor.hpp"
#include "sim/quadrotor_plant.hpp"

namespace swiftlet::sim {
namespace {

double stddev(const std::vector<double>& x) {
  double m = 0.0;
  for (double v : x) m += v;
  m /= static_cast<double>(x.size());
  double s = 0.0;
  for (double v : x) s += (v - m) * (v - m);
  return std::sqrt(s / static_cast<double>(x.size() - 1));
}

TEST(ImuModel, RestOnGroundReadsGravityWithConfiguredNoise) {
  QuadrotorPlant plant(msg::VehicleDescription{}, PlantParams{});
  ImuModelParams p;
  p.acc_bias0_sigma = p.gyro_bias0_sigma = 0.0;
  p.sigma_acc_bias_rw = p.sigma_gyro_bias_rw = 0.0;
  ImuModel imu(p, 7);
  const double dt = 1e-3;
  std::vector<double> ax, gz;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  const int n = 3000;
  for (int k = 0; k < n; ++k) {
    plant.step();
    const msg::ImuSample s = imu.sample(plant.state(), dt);
    EXPECT_EQ(s.header.stamp_ns, plant.state().t_ns);
    EXPECT_EQ(s.header.seq, static_cast<uint64_t>(k));
    mean += s.f_B / n;
    ax.push_back(s.f_B.x() - plant.state().f_B.x());
    gz.push_back(s.omega_B.z() - plant.state().omega_B.z());
  }
  EXPECT_LT((plant.state().f_B - Eigen::Vector3d(0, 0, 9.81)).norm(), 0.02);
  EXPECT_LT((mean - Eigen::Vector3d(0, 0, 9.81)).norm(), 0.05);
  EXPECT_NEAR(stddev(ax), p.sigma_acc_noise / std::sqrt(dt), 0.1 * p.sigma_acc_noise / std::sqrt(dt));
  EXPECT_NEAR(stddev(gz), p.sigma_gyro_noise / std::sqrt(dt),
              0.1 * p.sigma_gyro_noise / std::sqrt(dt));
}

TEST(ImuModel, BiasesFollowInitialSigmaAndRandomWalk) {
  ImuModelParams p;
  p.sigma_acc_noise = p.sigma_gyro_noise = 0.0;
  const int n_seeds = 1000, n_steps = 100;
  const double dt = 0.01;
  std::vector<double> b0, walk;
  const PlantState s;
  for (int seed = 0; seed < n_seeds; ++seed) {
    ImuModel imu(p, static_cast<uint64_t>(seed));
    b0.push_back(imu.acc_bias().y());
    for (int k = 0; k < n_steps; ++k) imu.sample(s, dt);
    walk.push_back(imu.acc_bias().z());
    EXPECT_EQ(imu.sample(s, dt).omega_B.x(), imu.gyro_bias().x());  // no noise: reads the bias
  }
  EXPECT_NEAR(stddev(b0), p.acc_bias0_sigma, 0.1 * p.acc_bias0_sigma);
  // b_z(T) = b_z(0) + walk: variance adds, T = n_steps dt.
  const double expected = std::sqrt(p.acc_bias0_sigma * p.acc_bias0_sigma +
                                    p.sigma_acc_bias_rw * p.sigma_acc_bias_rw * n_steps * dt);
  EXPECT_NEAR(stddev(walk), expected, 0.1 * expected);
}

TEST(ImuModel, SameSeedSameSamples) {
  ImuModel a(ImuModelParams{}, 42), b(ImuModelParams{}, 42), c(ImuModelParams{}, 43);
  PlantState s;
  s.f_B = Eigen::Vector3d(0, 0, kGravity_mps2);
  for (int k = 0; k < 100; ++k) {
    s.t_ns = k * 1'000'000;
    const msg::ImuSample sa = a.sample(s, 1e-3), sb = b.sample(s, 1e-3), sc = c.sample(s, 1e-3);
    EXPECT_EQ(sa.f_B, sb.f_B);
    EXPECT_EQ(sa.omega_B, sb.omega_B);
    EXPECT_NE(sa.f_B, sc.f_B);
  }
}

PlantState moving_state(int64_t t_ns) {
  PlantState s;
  s.t_ns = t_ns;
  const double t = ns_to_s(t_ns);
  s.p_WB = Eigen::Vector3d(std::sin(t), 2.0 * t, 1.0);
  s.q_WB = Eigen::Quaterniond(Eigen::AngleAxisd(0.3 * t, Eigen::Vector3d(1, 2, 3).normalized()));
  return s;
}

TEST(PoseSensor, RateLatencyAndNoise) {
  const msg::PoseSensorSpec p;
  PoseSensor sensor(p, VioDegradationParams{}, 3);
  std::vector<int64_t> stamps;
  std::vector<double> ep, eq;
  const int64_t latency_ns = 20'000'000;
  for (int64_t k = 0; k <= 30'000; ++k) {  // 30 s at 1 kHz
    const int64_t t = k * 1'000'000;
    sensor.observe(moving_state(t));
    msg::PoseMeasurement z;
    while (sensor.pop_ready(t, z)) {
      // Delivered on the first tick at or after capture + latency, stamped with capture time.
      EXPECT_GE(t - z.header.stamp_ns, latency_ns);
      EXPECT_LT(t - z.header.stamp_ns, latency_ns + 1'000'000);
      EXPECT_EQ(z.header.seq, stamps.size());
      EXPECT_EQ(z.sigma_p_m, p.sigma_p_m);
      EXPECT_EQ(z.sigma_q_rad, p.sigma_q_rad);
      stamps.push_back(z.header.stamp_ns);
      const PlantState truth = moving_state(z.header.stamp_ns);
      const Eigen::Vector3d dp = z.p_WB - truth.p_WB;
      const Eigen::AngleAxisd dq(truth.q_WB.conjugate() * z.q_WB);
      const Eigen::Vector3d dth = dq.angle() * dq.axis();
      for (int i = 0; i < 3; ++i) {
        ep.push_back(dp(i));
        eq.push_back(dth(i));
      }
    }
  }
  // 30 Hz over 30 s, the last capture not yet delivered.
  EXPECT_NEAR(static_cast<double>(stamps.size()), 900.0, 1.0);
  for (size_t i = 1; i < stamps.size(); ++i) {
    EXPECT_NEAR(static_cast<double>(stamps[i] - stamps[i - 1]), 1e9 / 30.0, 1e6);
  }
  EXPECT_NEAR(stddev(ep), p.sigma_p_m, 0.1 * p.sigma_p_m);
  EXPECT_NEAR(stddev(eq), p.sigma_q_rad, 0.1 * p.sigma_q_rad);
}

TEST(PoseSensor, NothingBeforeLatencyAndDropsOldestWhenNotPolled) {
  PoseSensor sensor(msg::PoseSensorSpec{}, VioDegradationParams{}, 1);
  msg::PoseMeasurement z;
  sensor.observe(moving_state(0));
  EXPECT_FALSE(sensor.pop_ready(19'999'999, z));
  EXPECT_TRUE(sensor.pop_ready(20'000'000, z));
  EXPECT_FALSE(sensor.pop_ready(20'000'000, z));
  // Never polled for 1 s: the ring keeps the newest captures, in order.
  for (int64_t k = 1; k <= 1000; ++k) sensor.observe(moving_state(k * 1'000'000));
  int64_t last = -1;
  int n = 0;
  while (sensor.pop_ready(2'000'000'000, z)) {
    EXPECT_GT(z.header.stamp_ns, last);
    last = z.header.stamp_ns;
    ++n;
  }
  EXPECT_GT(n, 0);
  EXPECT_LT(n, 30);
  EXPECT_EQ(last, 1'000'000'000);  // k = 30 captures on the 1/30 s grid end at t = 1 s
}

}  // namespace
}  // namespace swiftlet::sim
