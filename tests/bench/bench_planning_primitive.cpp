// SPDX-License-Identifier: Apache-2.0
// Planning benchmarks (DESIGN §8): generate one min-jerk primitive and run the input feasibility
// test, on random candidates in the ranges of Mueller et al. 2015 (thesis A.5.2, F.2.4).
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "pipelines/planning/input_feasibility.hpp"

namespace {

using swiftlet::planning::AxisState3;

struct Candidate {
  AxisState3 start, end;
  double T;
};

std::vector<Candidate> make_candidates(int n) {
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(-2.0, 2.0), dur(0.2, 4.0);
  std::vector<Candidate> c(static_cast<size_t>(n));
  for (auto& k : c) {
    for (AxisState3* s : {&k.start, &k.end}) {
      s->p = {u(rng), u(rng), u(rng)};
      s->v = {u(rng), u(rng), u(rng)};
      s->a = {u(rng), u(rng), u(rng)};
    }
    k.T = dur(rng);
  }
  return c;
}

void BM_MotionPrimitiveGenerateAndCheck(benchmark::State& state) {
  const std::vector<Candidate> cands = make_candidates(4096);
  const swiftlet::planning::InputLimits limits;  // thrust [5, 30] m/s², 20 rad/s
  size_t i = 0;
  int64_t feasible = 0;
  for (auto _ : state) {
    const Candidate& c = cands[i];
    i = (i + 1) & 4095;
    const swiftlet::planning::MinJerkPrimitive m(c.start, c.end, c.T);
    const auto r = swiftlet::planning::check_inputs(m, limits);
    feasible += r == swiftlet::planning::Feasibility::Feasible;
    benchmark::DoNotOptimize(r);
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["feasible_frac"] =
      benchmark::Counter(static_cast<double>(feasible) / static_cast<double>(state.iterations()));
}
BENCHMARK(BM_MotionPrimitiveGenerateAndCheck);

}  // namespace
