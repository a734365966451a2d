// SPDX-License-Identifier: Apache-2.0
// BM_PampcRtiIteration (DESIGN §6): one full SQP real-time iteration, N = 20, perception cost on
// (preparation + feedback), and BM_PampcRtiFeedback, the feedback phase alone, in a closed-loop
// hover-to-hover manoeuvre at the MPC's rate: each iteration the plant (the model with 3% less
// thrust, so the feedback has an error to correct) advances 10 ms.
#include <benchmark/benchmark.h>

#include "core/msg/gravity.hpp"
#include "pipelines/control/pampc/pampc_rti.hpp"

namespace {

using namespace swiftlet::control::pampc;

constexpr double kTick = 0.01;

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
  target.u_ref(0) = swiftlet::kGravity_mps2;
  for (int k = 0; k <= kHorizon; ++k) mpc.set_reference(k, target);
  mpc.prepare(x);
}

// Advances the plant one tick and restarts the manoeuvre once it has arrived.
void advance(PampcRti& mpc, StateVec& x, const PampcRti::Result& r) {
  InputVec u = r.ok ? r.u0 : InputVec(swiftlet::kGravity_mps2, 0.0, 0.0, 0.0);
  u(0) *= 0.97;
  x = mpc.predict(x, u, kTick);
  x.segment<4>(3).normalize();
  if ((x.segment<3>(0) - Eigen::Vector3d(1.0, 1.0, 1.0)).norm() < 0.02 && x.segment<3>(7).norm() < 0.05) setup(mpc, x);
}

void BM_PampcRtiIteration(benchmark::State& state) {
  PampcRti mpc;
  StateVec x;
  setup(mpc, x);
  int qp_iterations = 0;
  for (auto _ : state) {
    const PampcRti::Result r = mpc.feedback(x);
    benchmark::DoNotOptimize(r.u0.data());
    mpc.prepare(mpc.predict(x, r.u0, kTick));
    qp_iterations += mpc.last_qp().iterations;
    state.PauseTiming();
    advance(mpc, x, r);
    state.ResumeTiming();
  }
  state.counters["qp_iterations"] = benchmark::Counter(qp_iterations, benchmark::Counter::kAvgIterations);
}
BENCHMARK(BM_PampcRtiIteration)->Unit(benchmark::kMicrosecond);

void BM_PampcRtiFeedback(benchmark::State& state) {
  PampcRti mpc;
  StateVec x;
  setup(mpc, x);
  for (auto _ : state) {
    const PampcRti::Result r = mpc.feedback(x);
    benchmark::DoNotOptimize(r.u0.data());
    state.PauseTiming();
    mpc.prepare(mpc.predict(x, r.u0, kTick));
    advance(mpc, x, r);
    state.ResumeTiming();
  }
}
BENCHMARK(BM_PampcRtiFeedback)->Unit(benchmark::kMicrosecond);

}  // namespace
