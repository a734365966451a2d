// SPDX-License-Identifier: Apache-2.0
// Gap planner benchmark (DESIGN §6): 40,000 approach candidates (20×20×10 start grid × 10
// durations), each generated, sampled 20 times for the A.9 angle and scored with A.10; the
// feasibility test runs for candidates that would beat the current best (A.5.2 step (v)).
#include <benchmark/benchmark.h>

#include <Eigen/Geometry>

#include "pipelines/planning/gap_approach.hpp"
#include "pipelines/planning/gap_traverse.hpp"

namespace {

using namespace swiftlet::planning;

GapPose bench_gap() {
  Eigen::Matrix3d R0;
  R0.col(0) = Eigen::Vector3d::UnitY();
  R0.col(1) = Eigen::Vector3d::UnitZ();
  R0.col(2) = Eigen::Vector3d::UnitX();
  GapPose g;
  g.p_G = Eigen::Vector3d(0.0, 0.0, 1.5);
  g.R_G = (Eigen::AngleAxisd(20.0 * M_PI / 180.0, Eigen::Vector3d::UnitY()) *
           Eigen::AngleAxisd(30.0 * M_PI / 180.0, Eigen::Vector3d::UnitX()))
              .toRotationMatrix() *
          R0;
  return g;
}

void BM_GapApproach40k(benchmark::State& state) {
  const GapPose gap = bench_gap();
  const TraverseTrajectory tr = plan_traverse(gap, TraverseParams{});
  const ApproachParams prm;  // defaults: 20 × 20 × 10 starts × 10 durations, 20 samples
  GapApproachPlanner planner(prm);
  const Eigen::Vector3d hover(-3.0, 0.0, 1.5);
  for (auto _ : state) {
    const ApproachPlan& plan = planner.plan(hover, gap, tr);
    benchmark::DoNotOptimize(plan.cost);
  }
  state.counters["candidates"] = planner.n_candidates();
  state.counters["ok"] = planner.current().ok ? 1.0 : 0.0;
}
BENCHMARK(BM_GapApproach40k)->Unit(benchmark::kMillisecond);

void BM_GapTraverseSqp(benchmark::State& state) {
  const GapPose gap = bench_gap();
  for (auto _ : state) {
    const TraverseTrajectory tr = plan_traverse(gap, TraverseParams{});
    benchmark::DoNotOptimize(tr.t_c);
  }
}
BENCHMARK(BM_GapTraverseSqp)->Unit(benchmark::kMicrosecond);

}  // namespace
