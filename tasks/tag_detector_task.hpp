// SPDX-License-Identifier: Apache-2.0
// tag_detector, on data (camera frames, 20 Hz on the down camera, F.2.2): the newest frame from
// the frame pool → AprilTag detection (perception::TagDetector) → PnP of the pad's tag
// (perception::estimate_tag_pose) → the pad position in W from the newest vehicle estimate
// (perception::tag_in_world) → msg::TargetDetection stamped with the frame's capture time.
// Older frames waiting in the pool are released unseen. libapriltag allocates inside detect()
// (tag_detector.hpp); this task is outside the rate-loop/EKF/MPC path and never blocks them.
#pragma once
#include <array>
#include <vector>

#include "core/channel.hpp"
#include "core/frame_pool.hpp"
#include "core/histogram.hpp"
#include "core/msg/camera.hpp"
#include "core/msg/state_estimate.hpp"
#include "core/msg/target_detection.hpp"
#include "core/task.hpp"
#include "pipelines/perception/tag_detector.hpp"
#include "pipelines/perception/tag_pose.hpp"

namespace swiftlet::tasks {

class TagDetectorTask final : public Task {
 public:
  struct Stats {
    uint64_t frames = 0;
    uint64_t detections = 0;   // frames with a published pad position
    uint64_t rejected = 0;     // tags found whose pose failed (reprojection, geometry)
    Histogram detect_ns;       // detection + PnP per frame
  };
  TagDetectorTask(perception::TagDetector& detector, const perception::TagPoseParams& pose,
                  const msg::CameraDescription& camera, FramePool& frames, Channel<msg::StateEstimate>& estimate,
                  std::vector<Channel<msg::TargetDetection>*> out)
      : detector_(detector), pose_(pose), camera_(camera), frames_(frames), estimate_in_(estimate), out_(std::move(out)) {
    frames_.filled().set_wakeup(&wakeup());  // real-time runtime: a frame wakes the task
  }
  const TaskSpec& spec() const override { return spec_; }
  bool has_input() const override { return !frames_.filled().empty(); }
  void step(const Tick& tick) override;
  const Stats& stats() const { return stats_; }

 private:
  TaskSpec spec_{"tag_detector", OnData{}, 30, -1, 0};
  perception::TagDetector& detector_;
  perception::TagPoseParams pose_;
  msg::CameraDescription camera_;
  FramePool& frames_;
  Channel<msg::StateEstimate>& estimate_in_;
  std::vector<Channel<msg::TargetDetection>*> out_;
  msg::StateEstimate estimate_;
  std::array<perception::TagDetection, 8> found_{};
  uint64_t seq_ = 0;
  Stats stats_;
};

}  // namespace swiftlet::tasks
