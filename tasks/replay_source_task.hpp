// SPDX-License-Identifier: Apache-2.0
// replay_source, 1 kHz, top priority (the plant's slot): releases what a recording captured at
// the driver boundary — IMU, pose, range samples and camera frames — into the flight graph's
// sources at the tick it entered the recorded flight graph (its log time), so the flight graph
// sees exactly the inputs, in the same ticks and order, as when recorded.
#pragma once
#include <cstring>
#include <vector>

#include "core/channel.hpp"
#include "core/frame_pool.hpp"
#include "core/recorder.hpp"
#include "core/task.hpp"
#include "core/msg/time.hpp"

namespace swiftlet::tasks {

struct RecordedFrame {
  int64_t log_time_ns = 0;
  msg::CameraFrame frame;      // packed: stride = width
  std::vector<uint8_t> pixels;
};

class ReplaySourceTask final : public Task {
 public:
  struct Streams {
    std::vector<Recorded<msg::ImuSample>> imu;
    std::vector<Recorded<msg::PoseMeasurement>> pose;
    std::vector<Recorded<msg::RangeSample>> range;
    std::vector<RecordedFrame> frames;
  };
  struct Outputs {
    Channel<msg::ImuSample>& imu;
    Channel<msg::PoseMeasurement>& pose;
    Channel<msg::RangeSample>* range = nullptr;  // with range samples
    FramePool* frames = nullptr;                 // with camera frames
  };
  ReplaySourceTask(Streams in, Outputs out) : in_(std::move(in)), out_(out) {}
  const TaskSpec& spec() const override { return spec_; }
  void step(const Tick& tick) override {
    release(in_.imu, next_imu_, tick, [&](const auto& m) { out_.imu.push(m); });
    release(in_.pose, next_pose_, tick, [&](const auto& m) { out_.pose.push(m); });
    if (out_.range != nullptr) release(in_.range, next_range_, tick, [&](const auto& m) { out_.range->push(m); });
    if (out_.frames == nullptr) return;
    for (; next_frame_ < in_.frames.size() && in_.frames[next_frame_].log_time_ns <= tick.now_ns; ++next_frame_) {
      const RecordedFrame& r = in_.frames[next_frame_];
      uint32_t slot = 0;
      if (!out_.frames->acquire(slot)) continue;  // counted by the pool, as a camera would
      std::memcpy(out_.frames->data(slot), r.pixels.data(), r.pixels.size());
      msg::CameraFrame f = r.frame;
      f.slot = slot;
      out_.frames->publish(f);
    }
  }

 private:
  template <class T, class Push>
  static void release(const std::vector<Recorded<T>>& v, size_t& next, const Tick& tick, Push push) {
    for (; next < v.size() && v[next].log_time_ns <= tick.now_ns; ++next) push(v[next].msg);
  }
  TaskSpec spec_{.name = "replay_source", .trigger = Periodic{kNsPerMs, 0}, .priority = 99};
  Streams in_;
  Outputs out_;
  size_t next_imu_ = 0, next_pose_ = 0, next_range_ = 0, next_frame_ = 0;
};

}  // namespace swiftlet::tasks
