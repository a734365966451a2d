// SPDX-License-Identifier: Apache-2.0
// gap_detector, on data (every forward-camera frame, >= 30 Hz, A.3.1): the newest frame from the
// frame pool → perception::GapDetector (pattern quadrangles, 8-corner PnP, ROI tracking) →
// perception::GapPose (the body pose in W, with range-scaled noise) → msg::PoseMeasurement
// stamped with the capture time, for the EKF (which handles the latency) and observers. OpenCV
// allocates inside detect() (gap_detector.hpp); this task is outside the rate-loop/EKF/MPC path.
#pragma once
#include <vector>

#include <Eigen/Geometry>

#include "core/channel.hpp"
#include "core/publisher.hpp"
#include "core/frame_pool.hpp"
#include "tasks/frame_input.hpp"
#include "core/histogram.hpp"
#include "core/recorder.hpp"
#include "core/msg/camera.hpp"
#include "core/msg/gap_description.hpp"
#include "core/msg/pose_measurement.hpp"
#include "core/task.hpp"
#include "pipelines/perception/gap_detector.hpp"
#include "pipelines/perception/gap_pose.hpp"

namespace swiftlet::tasks {

class GapDetectorTask final : public Task {
 public:
  struct Stats {
    uint64_t frames = 0;
    uint64_t detections = 0;
    uint64_t from_roi = 0;
    Histogram detect_ns;  // detection + PnP per frame
  };
  GapDetectorTask(perception::GapDetector& detector, const perception::GapPoseParams& params, const msg::CameraDescription& camera,
                  const msg::GapDescription& gap, FramePool& frames, std::vector<Channel<msg::PoseMeasurement>*> out);
  const TaskSpec& spec() const override { return spec_; }
  bool has_input() const override { return !frames_.pool().empty(); }
  void step(const Tick& tick) override;
  const Stats& stats() const { return stats_; }
  // Its outputs, and the frames it takes (what crosses the driver boundary, for replay).
  void record_to(Recorder::Topic<msg::PoseMeasurement>* topic, Recorder::FrameTopic* frames) {
    out_.record_to(topic);
    frames_.record_to(frames);
  }

 private:
  TaskSpec spec_{.name = "gap_detector", .trigger = OnData{}, .priority = 30};
  perception::GapDetector& detector_;
  perception::GapPose pose_;
  FrameInput frames_;
  Publisher<msg::PoseMeasurement> out_;
  perception::GapDetection found_;
  Stats stats_;
};

}  // namespace swiftlet::tasks
