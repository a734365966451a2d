// SPDX-License-Identifier: Apache-2.0
// PAMPC QP solver benchmarks (DESIGN §6): one full interior-point solve of the N = 20, 10-state,
// 4-input OCP of an RTI iteration (hover linearization, 2.5 m position step, input boxes (B.11),
// (B.12) active in the first stages, velocity box (B.13)), cold and warm-started.
#include <benchmark/benchmark.h>

#include <cmath>
#include <memory>

#include "core/msg/gravity.hpp"
#include "pipelines/control/pampc/riccati_ipm.hpp"

namespace {

using swiftlet::control::pampc::PampcQp;
using swiftlet::control::pampc::PampcQpSolution;
using swiftlet::control::pampc::PampcQpSolver;
using swiftlet::control::pampc::QpInfo;

// States (p_WB, q_WB (w,x,y,z), v_WB), inputs (c, omega_B), linearized about hover with
// forward-Euler dt = 50 ms: p' = v, q_xyz' = omega/2, v' = c z_B + g with tilt coupling 2 c q.
PampcQp hover_step_qp() {
  constexpr double kDt = 0.05, kG = swiftlet::kGravity_mps2;
  PampcQp qp;
  PampcQp::MatXX A = PampcQp::MatXX::Identity();
  A.block<3, 3>(0, 7) = kDt * Eigen::Matrix3d::Identity();
  A(7, 5) = kDt * 2.0 * kG;   // v_x from q_y
  A(8, 4) = -kDt * 2.0 * kG;  // v_y from q_x
  PampcQp::MatXU B = PampcQp::MatXU::Zero();
  B(9, 0) = kDt;
  B.block<3, 3>(4, 1) = 0.5 * kDt * Eigen::Matrix3d::Identity();
  PampcQp::VecX b = PampcQp::VecX::Zero();
  b(9) = -kDt * kG;
  PampcQp::VecX q_diag;
  q_diag << 200, 200, 500, 50, 50, 50, 50, 10, 10, 10;
  PampcQp::VecX x_ref = PampcQp::VecX::Zero();
  x_ref(3) = 1.0;
  PampcQp::VecU r_diag(1.0, 1.0, 1.0, 1.0);
  PampcQp::VecU u_ref(kG, 0.0, 0.0, 0.0);
  for (int k = 0; k < 20; ++k) {
    qp.A[k] = A;
    qp.B[k] = B;
    qp.b[k] = b;
    qp.Q[k] = q_diag.asDiagonal();
    qp.q[k] = -(q_diag.cwiseProduct(x_ref));
    qp.R[k] = r_diag.asDiagonal();
    qp.r[k] = -(r_diag.cwiseProduct(u_ref));
    qp.S[k].setZero();
    qp.u_lo[k] << 2.0, -3.0, -3.0, -3.0;
    qp.u_hi[k] << 20.0, 3.0, 3.0, 3.0;
  }
  for (int k = 1; k <= 20; ++k) {
    qp.x_lo[k].tail<3>().setConstant(-2.0);
    qp.x_hi[k].tail<3>().setConstant(2.0);
  }
  qp.Q[20] = 2.0 * qp.Q[19];
  qp.q[20] = 2.0 * qp.q[19];
  qp.x0 = x_ref;
  qp.x0.head<3>() << 2.5, -2.0, 1.0;
  return qp;
}

int active_input_bounds(const PampcQpSolution& s) {
  int n = 0;
  for (int k = 0; k < 20; ++k) n += ((s.z_u_lo[k].array() > 1e-6) || (s.z_u_hi[k].array() > 1e-6)).count();
  return n;
}

void BM_RiccatiIpmSolve(benchmark::State& state) {
  const PampcQp qp = hover_step_qp();
  auto solver = std::make_unique<PampcQpSolver>();
  QpInfo info;
  for (auto _ : state) {
    info = solver->solve(qp);
    benchmark::DoNotOptimize(info);
  }
  if (!info.solved()) state.SkipWithError("QP not solved");
  state.counters["iterations"] = info.iterations;
  state.counters["active_input_bounds"] = active_input_bounds(solver->solution());
}
BENCHMARK(BM_RiccatiIpmSolve)->Unit(benchmark::kMicrosecond);

// RTI-like: warm start from the solution of the problem 10 ms earlier (x0 moved along the
// predicted trajectory plus a disturbance).
void BM_RiccatiIpmSolveWarm(benchmark::State& state) {
  PampcQp qp = hover_step_qp();
  auto solver = std::make_unique<PampcQpSolver>();
  solver->solve(qp);
  const PampcQpSolution previous = solver->solution();
  qp.x0 = 0.8 * previous.x[0] + 0.2 * previous.x[1];
  qp.x0(7) += 0.05;
  QpInfo info;
  for (auto _ : state) {
    info = solver->solve(qp, previous);
    benchmark::DoNotOptimize(info);
  }
  if (!info.solved()) state.SkipWithError("QP not solved");
  state.counters["iterations"] = info.iterations;
  state.counters["active_input_bounds"] = active_input_bounds(solver->solution());
}
BENCHMARK(BM_RiccatiIpmSolveWarm)->Unit(benchmark::kMicrosecond);

}  // namespace
