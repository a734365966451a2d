// SPDX-License-Identifier: Apache-2.0
// Tracing cost (DESIGN §4, §6): recording one slice and one stage into a track's ring, and one
// lockstep tick of a rate-loop-sized task (control::RateController::step + one stage) with and
// without a tracer, wrapped exactly as the runtime wraps it. Rings are emptied in bulk every
// 1024 iterations on the same thread (the writer's share, amortized, is included).
#include <benchmark/benchmark.h>

#include <atomic>
#include <cstdint>
#include <vector>

#include "core/clock.hpp"
#include "core/msg/gravity.hpp"
#include "core/runtime.hpp"
#include "core/msg/time.hpp"
#include "core/trace/tracer.hpp"
#include "pipelines/control/rate_controller.hpp"
#include "../unit/control/test_vehicle.hpp"

namespace swiftlet {
namespace {

constexpr size_t kRing = 8192;
constexpr uint64_t kDrainEvery = 1024;

void empty_ring(trace::TraceBuffer& b, std::vector<trace::Event>& scratch) {
  while (b.pop(scratch.data(), scratch.size()) > 0) {
  }
}

void BM_TraceSlice(benchmark::State& state) {
  trace::Tracer tracer(kRing);
  const uint16_t track = tracer.add_track("bench");
  trace::TaskTrace tr;
  tr.attach(&tracer.buffer(track), track, trace::intern("bench"));
  std::vector<trace::Event> scratch(kRing);
  int64_t t = 0;
  uint64_t i = 0;
  for (auto _ : state) {
    tr.begin_slice(t);
    tr.end_slice(t + 250);
    t += 1000;
    if (++i % kDrainEvery == 0) empty_ring(tracer.buffer(track), scratch);
  }
  if (tracer.dropped_total() != 0) state.SkipWithError("dropped events");
}
BENCHMARK(BM_TraceSlice);

void BM_TraceStage(benchmark::State& state) {
  trace::Tracer tracer(kRing);
  const uint16_t track = tracer.add_track("bench");
  trace::TaskTrace tr;
  tr.attach(&tracer.buffer(track), track, trace::intern("bench"));
  const uint16_t stage = trace::intern("bench_stage");
  std::vector<trace::Event> scratch(kRing);
  uint64_t i = 0;
  tr.begin_slice(0);
  for (auto _ : state) {
    tr.stage(stage, i);
    if (++i % kDrainEvery == 0) {
      empty_ring(tracer.buffer(track), scratch);
      tr.begin_slice(static_cast<int64_t>(i) * 1000);
    }
  }
  if (tracer.dropped_total() != 0) state.SkipWithError("dropped events");
}
BENCHMARK(BM_TraceStage);

// The rate loop's work without its channels: LQR + allocation, then one traced stage.
class RateStepTask final : public Task {
 public:
  explicit RateStepTask(control::RateController& rc) : rc_(rc) {
    cmd_.armed = true;
    cmd_.c_mps2 = kGravity_mps2;
    cmd_.omega_B_des = Eigen::Vector3d(0.5, -0.3, 0.2);
  }
  const TaskSpec& spec() const override { return spec_; }
  void step(const Tick& tick) override {
    const double dt_s = tick.dt_ns > 0 ? ns_to_s(tick.dt_ns) : 1e-3;
    out_ = rc_.step(cmd_, omega_B_, dt_s);
    omega_B_.x() += 1e-9;  // keep the input changing
    trace_stage(kMotorCommand, ++trace_id_);
  }
  const msg::MotorCommand& out() const { return out_; }

 private:
  const uint16_t kMotorCommand = trace_name("motor_command");
  TaskSpec spec_{"rate_loop", Periodic{kNsPerMs, 0}, 90, -1, 0};
  control::RateController& rc_;
  msg::RateThrustCommand cmd_;
  Eigen::Vector3d omega_B_{0.1, 0.05, -0.02};
  msg::MotorCommand out_;
  uint64_t trace_id_ = 0;
};

void rate_loop_tick(benchmark::State& state, bool traced) {
  control::RateController rc;
  if (!rc.init(control::test::foldable_vehicle(), {})) {
    state.SkipWithError("init failed");
    return;
  }
  RateStepTask task(rc);
  VirtualClock clock;
  LockstepRuntime rt(clock, kNsPerMs);
  rt.add(task);
  trace::Tracer tracer(kRing);
  if (traced) rt.set_tracer(&tracer);
  std::vector<trace::Event> scratch(kRing);
  const std::atomic<bool> stop{false};
  int64_t t = 0;
  uint64_t i = 0;
  for (auto _ : state) {
    rt.run_until(t, stop);  // exactly one tick
    t += kNsPerMs;
    benchmark::DoNotOptimize(task.out());
    if (traced && ++i % kDrainEvery == 0) empty_ring(tracer.buffer(0), scratch);
  }
  if (tracer.dropped_total() != 0) state.SkipWithError("dropped events");
}

void BM_RateLoopTickUntraced(benchmark::State& state) { rate_loop_tick(state, false); }
void BM_RateLoopTickTraced(benchmark::State& state) { rate_loop_tick(state, true); }
BENCHMARK(BM_RateLoopTickUntraced);
BENCHMARK(BM_RateLoopTickTraced);

}  // namespace
}  // namespace swiftlet
