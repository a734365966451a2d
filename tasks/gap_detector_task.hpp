// SPDX-License-Identifier: Apache-2.0
// gap_detector, on data (every forward-camera frame, >= 30 Hz, A.3.1): the newest frame from the
// frame pool → perception::GapDetector (pattern quadrangles, 8-corner PnP, ROI tracking), then
//  - gap (App. A, camera mode): perception::GapPose (the body pose in W from the known gap, with
//    range-scaled noise) → msg::PoseMeasurement stamped with the capture time, for the EKF;
//  - fold_gap (E.4.4, camera mode; the detector measuring the gap's size): the gap in W from the
//    vehicle estimate at or before the capture (a short history, as the tag detector keeps) →
//    msg::GapSighting, for the mission's morphology choice.
// OpenCV allocates inside detect() (gap_detector.hpp): each frame is processed inside the task's
// per-frame arena (core/heap.hpp), so those allocations never reach the heap in flight.
#pragma once
#include <memory>
#include <vector>

#include <Eigen/Geometry>

#include "core/channel.hpp"
#include "core/publisher.hpp"
#include "core/frame_pool.hpp"
#include "core/heap.hpp"
#include "tasks/frame_input.hpp"
#include "core/histogram.hpp"
#include "core/recorder.hpp"
#include "core/msg/camera.hpp"
#include "core/msg/gap_description.hpp"
#include "core/msg/gap_sighting.hpp"
#include "core/msg/pose_measurement.hpp"
#include "core/msg/state_estimate.hpp"
#include "pipelines/estimation/estimate_history.hpp"
#include "core/task.hpp"
#include "pipelines/perception/gap_detector.hpp"
#include "pipelines/perception/gap_pose.hpp"

namespace swiftlet::tasks {

// The gap in W for the mission: the vehicle estimates in, sightings out.
struct GapSightingOutputs {
  Channel<msg::StateEstimate>* estimate = nullptr;
  std::vector<Channel<msg::GapSighting>*> out;
};

class GapDetectorTask final : public Task {
 public:
  struct Stats {
    uint64_t frames = 0;
    uint64_t detections = 0;
    uint64_t from_roi = 0;
    Histogram detect_ns;  // detection + PnP per frame
  };
  using Sightings = GapSightingOutputs;
  GapDetectorTask(perception::GapDetector& detector, const perception::GapPoseParams& params, const msg::CameraDescription& camera,
                  const msg::GapDescription& gap, FramePool& frames, std::vector<Channel<msg::PoseMeasurement>*> out,
                  double arena_mb, Sightings sightings = {});
  const TaskSpec& spec() const override { return spec_; }
  bool has_input() const override { return !frames_.pool().empty(); }
  void step(const Tick& tick) override;
  const Stats& stats() const { return stats_; }
  const heap::Arena* arena() const { return arena_.get(); }
  // Its outputs, and the frames it takes (what crosses the driver boundary, for replay).
  void record_to(Recorder::Topic<msg::PoseMeasurement>* topic, Recorder::FrameTopic* frames) {
    out_.record_to(topic);
    frames_.record_to(frames);
  }
  void record_sightings_to(Recorder::Topic<msg::GapSighting>* topic) { sightings_out_.record_to(topic); }

 private:
  TaskSpec spec_{.name = "gap_detector", .trigger = OnData{}, .priority = 30};
  perception::GapDetector& detector_;
  perception::GapPose pose_;
  FrameInput frames_;
  Publisher<msg::PoseMeasurement> out_;
  msg::CameraDescription camera_;
  Channel<msg::StateEstimate>* estimate_in_;
  Publisher<msg::GapSighting> sightings_out_;
  estimation::EstimateHistory<32> history_;
  perception::GapDetection found_;
  Stats stats_;
  std::unique_ptr<heap::Arena> arena_;  // nullptr: frames are processed on the heap
};

}  // namespace swiftlet::tasks
