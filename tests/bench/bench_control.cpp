// SPDX-License-Identifier: Apache-2.0
// Control benchmarks (DESIGN §6): Riccati cold/warm (E.10), one 1 kHz rate-loop tick and one
// morphology-transition step of the rate loop (E.3.2).
#include <array>

#include <benchmark/benchmark.h>

#include "core/msg/gravity.hpp"
#include "core/msg/vehicle.hpp"
#include "pipelines/control/care_solver.hpp"
#include "pipelines/control/morphology_model.hpp"
#include "pipelines/control/rate_controller.hpp"
#include "pipelines/control/rate_lqr.hpp"
#include "../unit/control/test_vehicle.hpp"

namespace {

using swiftlet::control::Matrix63d;
using swiftlet::control::Matrix6d;

swiftlet::msg::VehicleDescription bench_vehicle() { return swiftlet::control::test::foldable_vehicle(); }

struct Problem {
  Matrix6d A;
  Matrix63d B;
  Matrix6d Q = Matrix6d::Zero();
  Eigen::Matrix3d R;
  explicit Problem(const Eigen::Matrix3d& J) {
    const swiftlet::control::RateLqrParams p;
    swiftlet::control::RateLqr::linear_model(J, 0.03, A, B);
    Q.diagonal() << p.q_omega, p.q_tau;
    R = p.r_tau.asDiagonal();
  }
};

Eigen::Matrix3d inertia_x() {
  const auto v = bench_vehicle();
  return swiftlet::control::compute_morphology(v, v.theta_rad).J_B;
}

void BM_RiccatiCold(benchmark::State& state) {
  const Problem pr(inertia_x());
  Matrix6d P;
  for (auto _ : state) {
    const auto r = swiftlet::control::solve_care_cold(pr.A, pr.B, pr.Q, pr.R, P);
    benchmark::DoNotOptimize(P);
    if (!r.success()) state.SkipWithError("cold CARE failed");
  }
}
BENCHMARK(BM_RiccatiCold);

// Morphology X -> X with a 5 % inertia change, warm-started from the X solution.
void BM_RiccatiWarm(benchmark::State& state) {
  const Eigen::Matrix3d J = inertia_x();
  const Problem pr0(J);
  const Problem pr1(1.05 * J);
  Matrix6d P0;
  swiftlet::control::solve_care_cold(pr0.A, pr0.B, pr0.Q, pr0.R, P0);
  int iterations = 0;
  for (auto _ : state) {
    Matrix6d P = P0;
    const auto r = swiftlet::control::solve_care_warm(pr1.A, pr1.B, pr1.Q, pr1.R, P);
    benchmark::DoNotOptimize(P);
    iterations = r.newton_iterations;
    if (!r.success()) state.SkipWithError("warm CARE failed");
  }
  state.counters["newton_iterations"] = iterations;
}
BENCHMARK(BM_RiccatiWarm);

void BM_RateLoopTick(benchmark::State& state) {
  swiftlet::control::RateController rc;
  if (!rc.init(bench_vehicle(), {})) {
    state.SkipWithError("init failed");
    return;
  }
  swiftlet::msg::RateThrustCommand cmd;
  cmd.armed = true;
  cmd.c_mps2 = swiftlet::kGravity_mps2;
  cmd.omega_B_des = Eigen::Vector3d(0.5, -0.3, 0.2);
  Eigen::Vector3d omega_B(0.1, 0.05, -0.02);
  for (auto _ : state) {
    const auto out = rc.step(cmd, omega_B, 0.001);
    benchmark::DoNotOptimize(out);
    omega_B.x() += 1e-9;  // keep the input changing
  }
}
BENCHMARK(BM_RateLoopTick);

// One step of an in-flight transition (E.3.2), as the rate loop runs it inside a tick: the
// morphology model with overlap losses (E.1-E.3, E.12), the warm-started Riccati solve (E.10) and
// the allocation inverse, alternating between two arm configurations 0.05 rad apart (X and X
// with every arm turned by 0.05 rad: one transition step).
void BM_RateLoopMorphStep(benchmark::State& state) {
  auto v = bench_vehicle();
  v.overlap_loss_rotor = 0.73;
  v.overlap_loss_body = 1.0;
  swiftlet::control::RateController rc;
  if (!rc.init(v, {})) {
    state.SkipWithError("init failed");
    return;
  }
  std::array<double, 4> a = v.theta_rad, b = v.theta_rad;
  for (double& t : b) t += 0.05;
  bool flip = false;
  for (auto _ : state) {
    flip = !flip;
    if (!rc.set_arm_angles(flip ? b : a)) state.SkipWithError("morphology step refused");
    benchmark::DoNotOptimize(rc.gain());
  }
}
BENCHMARK(BM_RateLoopMorphStep);

}  // namespace
