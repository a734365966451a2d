// SPDX-License-Identifier: Apache-2.0
// Where camera frames cross the driver boundary into a detector task: the newest frame of the
// pool (older ones go back unseen), recorded on the way in when recording, so that a replay
// feeds the detector exactly these frames at exactly these ticks.
#pragma once
#include <cstdint>

#include "core/frame_pool.hpp"
#include "core/recorder.hpp"

namespace swiftlet::tasks {

class FrameInput {
 public:
  explicit FrameInput(FramePool& pool) : pool_(pool) {}
  void record_to(Recorder::FrameTopic* topic) { rec_ = topic; }
  bool take_latest(int64_t now_ns, msg::CameraFrame& frame) {
    if (!pool_.take_latest(frame)) return false;
    if (rec_ != nullptr) rec_->push(now_ns, frame, pool_.data(frame.slot));
    return true;
  }
  FramePool& pool() { return pool_; }
  const FramePool& pool() const { return pool_; }

 private:
  FramePool& pool_;
  Recorder::FrameTopic* rec_ = nullptr;
};

}  // namespace swiftlet::tasks
