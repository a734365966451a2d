// SPDX-License-Identifier: Apache-2.0
// recorder, 50 Hz, lowest priority: drains the recorder's topics into the MCAP file and closes a
// chunk every flush_period so a killed process loses at most that much of the log.
#pragma once
#include "core/recorder.hpp"
#include "core/task.hpp"
#include "core/msg/time.hpp"

namespace swiftlet::tasks {

class RecorderTask final : public Task {
 public:
  explicit RecorderTask(Recorder& recorder, int64_t flush_period_ns = kNsPerS / 2)
      : recorder_(recorder), flush_period_ns_(flush_period_ns) {}
  const TaskSpec& spec() const override { return spec_; }
  void step(const Tick& tick) override {
    recorder_.drain();
    if (tick.now_ns - last_flush_ns_ >= flush_period_ns_) {
      recorder_.flush();
      last_flush_ns_ = tick.now_ns;
    }
  }

 private:
  TaskSpec spec_{.name = "recorder", .trigger = Periodic{20 * kNsPerMs, 0}, .priority = 1};
  Recorder& recorder_;
  int64_t flush_period_ns_;
  int64_t last_flush_ns_ = 0;
};

}  // namespace swiftlet::tasks
