// SPDX-License-Identifier: Apache-2.0
// tag_detector, on data (camera frames, 20 Hz on the down camera, F.2.2): the newest frame from
// the frame pool → AprilTag detection (perception::TagDetector) → PnP of the pad's tag
// (perception::estimate_tag_pose) → the pad position in W from the vehicle estimate at the
// frame's capture time (perception::tag_in_world) → msg::TargetDetection stamped with that time.
// Estimates (250 Hz) are drained into a short history on every frame: the one used is the last
// at or before the capture, not the newest — at 5 m/s, 20 ms of staleness is 10 cm on the pad.
// Older frames waiting in the pool are released unseen. libapriltag allocates inside detect():
// each frame is processed inside the task's per-frame arena (core/heap.hpp), so those
// allocations never reach the heap in flight.
#pragma once
#include <array>
#include <memory>
#include <vector>

#include "core/channel.hpp"
#include "core/publisher.hpp"
#include "core/frame_pool.hpp"
#include "core/heap.hpp"
#include "tasks/frame_input.hpp"
#include "core/histogram.hpp"
#include "core/recorder.hpp"
#include "core/msg/camera.hpp"
#include "core/msg/state_estimate.hpp"
#include "core/msg/target_detection.hpp"
#include "pipelines/estimation/estimate_history.hpp"
#include "core/task.hpp"
#include "core/msg/time.hpp"
#include "pipelines/perception/tag_detector.hpp"
#include "pipelines/perception/tag_pose.hpp"

namespace swiftlet::tasks {

class TagDetectorTask final : public Task {
 public:
  struct Stats {
    uint64_t frames = 0;
    uint64_t detections = 0;   // frames with a published pad position
    uint64_t rejected = 0;     // tags found whose pose failed (reprojection, geometry)
    uint64_t no_estimate = 0;  // tags found with no vehicle estimate within kMaxEstimateAge of the capture
    Histogram detect_ns;       // detection + PnP per frame
  };
  TagDetectorTask(perception::TagDetector& detector, const perception::TagPoseParams& pose,
                  const msg::CameraDescription& camera, FramePool& frames, Channel<msg::StateEstimate>& estimate,
                  std::vector<Channel<msg::TargetDetection>*> out, double arena_mb);
  const TaskSpec& spec() const override { return spec_; }
  bool has_input() const override { return !frames_.pool().empty(); }
  void step(const Tick& tick) override;
  const Stats& stats() const { return stats_; }
  const heap::Arena* arena() const { return arena_.get(); }
  // Its outputs, and the frames it takes (what crosses the driver boundary, for replay).
  void record_to(Recorder::Topic<msg::TargetDetection>* topic, Recorder::FrameTopic* frames) {
    out_.record_to(topic);
    frames_.record_to(frames);
  }

 private:
  TaskSpec spec_{.name = "tag_detector", .trigger = OnData{}, .priority = 30};
  perception::TagDetector& detector_;
  perception::TagPoseParams pose_;
  msg::CameraDescription camera_;
  FrameInput frames_;
  Channel<msg::StateEstimate>& estimate_in_;
  Publisher<msg::TargetDetection> out_;
  // 32: 128 ms at 250 Hz covers a frame period and the detection time.
  estimation::EstimateHistory<32> history_;
  // An estimate older than this at capture is not used: after a pause in frames the queue holds
  // only old estimates (it drops the newest when full), and a pose seconds old puts the pad metres off.
  static constexpr int64_t kMaxEstimateAge = 20 * kNsPerMs;
  std::array<perception::TagDetection, 8> found_{};
  Stats stats_;
  std::unique_ptr<heap::Arena> arena_;  // nullptr: frames are processed on the heap
};

}  // namespace swiftlet::tasks
