// SPDX-License-Identifier: Apache-2.0
// PAMPC model benchmarks (B.3–B.10): one stage linearization (RK4 + exact Jacobians, perception
// residuals + Jacobians, Gauss–Newton blocks) and a full N = 20 horizon of them. Budget: the
// whole horizon well under ~60 us so one SQP iteration fits the 100 Hz loop.
#include <benchmark/benchmark.h>

#include <array>

#include <Eigen/Geometry>

#include "core/msg/gravity.hpp"
#include "pipelines/control/pampc/pampc_model.hpp"

namespace {

using namespace swiftlet::control::pampc;

struct BenchStage {
  PampcModel model{PampcModelParams{}};
  StateVec x;
  InputVec u;
  StageReference ref;
  StageWeights w = model.stage_weights();
  BenchStage() {
    const Eigen::Quaterniond q(Eigen::AngleAxisd(0.3, Eigen::Vector3d(0.1, 0.4, 1.0).normalized()));
    x << 0.2, -0.1, 1.0, q.w(), q.x(), q.y(), q.z(), 1.0, 0.5, -0.2;
    u << 10.5, 0.3, -0.2, 0.1;
    ref.x_ref = x;
    ref.x_ref(0) += 1.0;
    ref.u_ref << swiftlet::kGravity_mps2, 0.0, 0.0, 0.0;
  }
};

void BM_PampcStageLinearize(benchmark::State& state) {
  BenchStage s;
  StageQp qp;
  for (auto _ : state) {
    s.model.linearize_stage(s.x, s.u, s.x, s.ref, s.w, qp);
    benchmark::DoNotOptimize(qp);
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_PampcStageLinearize);

void BM_PampcHorizonLinearize(benchmark::State& state) {
  BenchStage s;
  constexpr int kN = 20;
  std::array<StateVec, kN + 1> xs;
  xs[0] = s.x;
  for (int k = 0; k < kN; ++k) xs[k + 1] = s.model.rk4(xs[k], s.u);
  std::array<StageQp, kN> qps;
  for (auto _ : state) {
    for (int k = 0; k < kN; ++k) s.model.linearize_stage(xs[k], s.u, xs[k + 1], s.ref, s.w, qps[k]);
    benchmark::DoNotOptimize(qps);
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_PampcHorizonLinearize);

}  // namespace
