// SPDX-License-Identifier: Apache-2.0
// recorder, 50 Hz, lowest priority: drains the recorder's topics into the MCAP file and closes a
// chunk every flush_period so a killed process loses at most that much of the log. A stall (the
// sim's fault.recorder_stall) makes every step inside a window take that much longer, as a slow
// disk would: the producers' queues fill and drop, counted, and no flight task waits.
#pragma once
#include <chrono>
#include <thread>

#include "core/recorder.hpp"
#include "core/task.hpp"
#include "core/msg/time.hpp"

namespace swiftlet::tasks {

class RecorderTask final : public Task {
 public:
  explicit RecorderTask(Recorder& recorder, int64_t flush_period_ns = kNsPerS / 2)
      : recorder_(recorder), flush_period_ns_(flush_period_ns) {}
  const TaskSpec& spec() const override { return spec_; }
  struct Stall {
    int64_t from_ns = 0, to_ns = 0;  // runtime time
    int64_t per_step_ns = 0;
  };
  void stall(Stall s) { stall_ = s; }
  void step(const Tick& tick) override {
    if (tick.now_ns >= stall_.from_ns && tick.now_ns < stall_.to_ns) {
      std::this_thread::sleep_for(std::chrono::nanoseconds(stall_.per_step_ns));  // io task: it may block
    }
    recorder_.drain();
    if (tick.now_ns - last_flush_ns_ >= flush_period_ns_) {
      recorder_.flush();
      last_flush_ns_ = tick.now_ns;
    }
  }

 private:
  TaskSpec spec_{.name = "recorder", .trigger = Periodic{20 * kNsPerMs, 0}, .priority = 1, .io = true};
  Recorder& recorder_;
  int64_t flush_period_ns_;
  int64_t last_flush_ns_ = 0;
  Stall stall_;
};

}  // namespace swiftlet::tasks
