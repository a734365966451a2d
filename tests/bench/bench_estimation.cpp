// SPDX-License-Identifier: Apache-2.0
// Vehicle EKF timings (DESIGN §6): one 1 kHz IMU propagation, and a pose captured 20 ms ago
// (rollback, correction and re-propagation through 20 stored samples).
#include <benchmark/benchmark.h>

#include <cstdint>

#include "core/msg/gravity.hpp"
#include "pipelines/estimation/ekf.hpp"

namespace swiftlet::estimation {
namespace {

constexpr int64_t kMs = 1'000'000;

msg::ImuSample imu_at(int64_t stamp_ns) {
  msg::ImuSample imu;
  imu.header.stamp_ns = stamp_ns;
  // Hovering still: the state stays bounded however many iterations run, and a pose taken from
  // the newest estimate is also consistent with the state 20 ms ago (the cost does not depend
  // on the values).
  imu.f_B = Eigen::Vector3d(0.0, 0.0, kGravity_mps2);
  imu.omega_B = Eigen::Vector3d::Zero();
  return imu;
}

void BM_EkfPropagate(benchmark::State& state) {
  Ekf ekf;
  ekf.init(EkfParams{});
  ekf.reset(msg::StateEstimate{}, 0);
  int64_t t = 0;
  for (auto _ : state) {
    t += kMs;
    ekf.propagate(imu_at(t));
    benchmark::DoNotOptimize(ekf.covariance().data());
  }
}
BENCHMARK(BM_EkfPropagate);

void BM_EkfDelayedUpdate(benchmark::State& state) {
  Ekf ekf;
  ekf.init(EkfParams{});
  ekf.reset(msg::StateEstimate{}, 0);
  int64_t t = 0;
  msg::PoseMeasurement z;
  z.has_attitude = true;
  for (auto _ : state) {
    state.PauseTiming();
    for (int k = 0; k < 33; ++k) ekf.propagate(imu_at(t += kMs));  // 30 Hz pose period
    z.header.stamp_ns = t - 20 * kMs;
    z.p_WB = ekf.estimate().p_WB;  // consistent measurement: never gated
    z.q_WB = ekf.estimate().q_WB;
    state.ResumeTiming();
    if (ekf.update_pose(z) != UpdateStatus::Applied) {
      state.SkipWithError("update not applied");
      break;
    }
  }
}
BENCHMARK(BM_EkfDelayedUpdate);

}  // namespace
}  // namespace swiftlet::estimation
