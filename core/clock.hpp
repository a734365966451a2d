// SPDX-License-Identifier: Apache-2.0
// Clocks: the runtime's time base. Tasks see time only through Tick (task.hpp); the lockstep
// runtime drives a VirtualClock, the real-time runtime a MonotonicClock. monotonic_now_ns() is
// wall time for statistics (execution time, latency) and never feeds control.
#pragma once
#include <atomic>
#include <cstdint>

namespace swiftlet {

int64_t monotonic_now_ns();
// CPU time consumed by the calling thread: what a step costs, excluding preemption.
int64_t thread_cpu_now_ns();

// The clock pipeline latencies (imu_to_motor, ...) and the samples' wall_ns stamps run on:
// monotonic time minus the time the lockstep runtime spent inside the simulated world's tasks
// (rendering a camera frame between sensor_io and the rate loop is not flight latency: onboard
// the world does not run in the flight graph's thread). In the real-time runtime nothing is
// excluded and it is monotonic time.
int64_t latency_clock_now_ns();
void exclude_from_latency_clock(int64_t ns);

class Clock {
 public:
  virtual ~Clock() = default;
  virtual int64_t now_ns() const = 0;
};

class VirtualClock final : public Clock {
 public:
  int64_t now_ns() const override { return t_ns_.load(std::memory_order_relaxed); }
  void set(int64_t t_ns) { t_ns_.store(t_ns, std::memory_order_relaxed); }

 private:
  std::atomic<int64_t> t_ns_{0};
};

// Monotonic time since the clock's epoch (construction or reset), so runs start near t = 0.
class MonotonicClock final : public Clock {
 public:
  MonotonicClock() : epoch_ns_(monotonic_now_ns()) {}
  int64_t now_ns() const override { return monotonic_now_ns() - epoch_ns_; }
  int64_t epoch_ns() const { return epoch_ns_; }
  void reset_epoch(int64_t epoch_ns) { epoch_ns_ = epoch_ns; }

 private:
  int64_t epoch_ns_;
};

}  // namespace swiftlet
