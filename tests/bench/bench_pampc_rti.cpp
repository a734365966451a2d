// SPDX-License-Identifier: Apache-2.0
// BM_PampcRtiIteration (DESIGN §6): one full SQP real-time iteration, N = 20, perception cost on
// (preparation + feedback), and the feedback phase alone, in a hover-to-hover manoeuvre.
#include <benchmark/benchmark.h>

#include "pipelines/control/pampc/pampc_rti.hpp"

namespace {

using namespace swiftlet::control::pampc;

StateVec hover_at(const Eigen::Vector3d& p) {
  StateVec x = StateVec::Zero();
  x.segment<3>(0) = p;
  x(3) = 1.0;
  return x;
}

void setup(PampcRti& mpc, StateVec& x) {
  PampcRtiParams params;
  params.model.p_f_W = Eigen::Vector3d(3.0, 0.5, 0.0);
  mpc.init(params);
  x = hover_at({0.0, 0.0, 1.0});
  mpc.reset(x);
  StageReference target;
  target.x_ref = hover_at({1.0, 1.0, 1.0});
  target.u_ref(0) = 9.81;
  for (int k = 0; k <= kHorizon; ++k) mpc.set_reference(k, target);
}

void BM_PampcRtiIteration(benchmark::State& state) {
  PampcRti mpc;
  StateVec x;
  setup(mpc, x);
  const PampcModel plant(mpc.model().params());
  int iterations = 0;
  for (auto _ : state) {
    mpc.prepare();
    const PampcRti::Result r = mpc.feedback(x);
    iterations += r.qp.iterations;
    benchmark::DoNotOptimize(r.u0.data());
    state.PauseTiming();
    if (r.ok) x = plant.rk4(x, r.u0 * 1.0);  // keep the problem moving (0.1 s per step here)
    if ((x.segment<3>(0) - hover_at({1, 1, 1}).segment<3>(0)).norm() < 0.02) setup(mpc, x);
    state.ResumeTiming();
  }
  state.counters["qp_iterations"] = benchmark::Counter(iterations, benchmark::Counter::kAvgIterations);
}
BENCHMARK(BM_PampcRtiIteration)->Unit(benchmark::kMicrosecond);

void BM_PampcRtiFeedback(benchmark::State& state) {
  PampcRti mpc;
  StateVec x;
  setup(mpc, x);
  const PampcModel plant(mpc.model().params());
  for (auto _ : state) {
    state.PauseTiming();
    mpc.prepare();
    state.ResumeTiming();
    const PampcRti::Result r = mpc.feedback(x);
    benchmark::DoNotOptimize(r.u0.data());
    state.PauseTiming();
    if (r.ok) x = plant.rk4(x, r.u0);
    if ((x.segment<3>(0) - hover_at({1, 1, 1}).segment<3>(0)).norm() < 0.02) setup(mpc, x);
    state.ResumeTiming();
  }
}
BENCHMARK(BM_PampcRtiFeedback)->Unit(benchmark::kMicrosecond);

}  // namespace
