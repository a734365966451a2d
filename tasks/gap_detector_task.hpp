// SPDX-License-Identifier: Apache-2.0
// gap_detector, on data (every forward-camera frame, >= 30 Hz, A.3.1): the newest frame from the
// frame pool → perception::GapDetector (pattern quadrangles, 8-corner PnP, ROI tracking) → the
// camera's pose relative to the gap → the body pose in W through the gap's pose in W and the
// camera mounting, T_WB = T_WG T_CG^-1 T_BC^-1 → msg::PoseMeasurement stamped with the capture
// time, for the EKF (which handles the latency) and observers.
//
// W here is anchored on the gap: the mission plans against the gap's pose in W, so the estimate
// the detections give is the vehicle's state relative to the gap (A.3.1) expressed in W; the
// gap's inclination relative to gravity is the only prior (the IMU would observe it otherwise).
// The measurement noise grows with range (sigma_p_per_m; the detector's pose error is ~0.5 % of
// the distance up to 4 m, measured on rendered frames). OpenCV allocates inside detect()
// (gap_detector.hpp); this task is outside the rate-loop/EKF/MPC path.
#pragma once
#include <vector>

#include <Eigen/Geometry>

#include "core/channel.hpp"
#include "core/frame_pool.hpp"
#include "core/histogram.hpp"
#include "core/recorder.hpp"
#include "core/msg/camera.hpp"
#include "core/msg/gap_description.hpp"
#include "core/msg/pose_measurement.hpp"
#include "core/task.hpp"
#include "pipelines/perception/gap_detector.hpp"

namespace swiftlet::tasks {

struct GapPoseParams {
  double sigma_p_min_m = 0.005;  // position noise floor, 1-sigma per axis
  double sigma_p_per_m = 0.01;   // plus this per metre of camera-to-gap distance
  double sigma_q_rad = 0.02;     // attitude noise, 1-sigma per axis

  template <class V> void visit(V& v) {
    v.num("sigma_p_min_m", sigma_p_min_m, 1e-5, 10.0, "gap pose position noise floor, m");
    v.num("sigma_p_per_m", sigma_p_per_m, 0.0, 10.0, "gap pose position noise per metre of range");
    v.num("sigma_q_rad", sigma_q_rad, 1e-5, 3.0, "gap pose attitude noise, rad");
  }
};

class GapDetectorTask final : public Task {
 public:
  struct Stats {
    uint64_t frames = 0;
    uint64_t detections = 0;
    uint64_t from_roi = 0;
    Histogram detect_ns;  // detection + PnP per frame
  };
  GapDetectorTask(perception::GapDetector& detector, const GapPoseParams& params, const msg::CameraDescription& camera,
                  const msg::GapDescription& gap, FramePool& frames, std::vector<Channel<msg::PoseMeasurement>*> out);
  const TaskSpec& spec() const override { return spec_; }
  bool has_input() const override { return !frames_.filled().empty(); }
  void step(const Tick& tick) override;
  const Stats& stats() const { return stats_; }
  void record_to(Recorder::Topic<msg::PoseMeasurement>* topic) { rec_ = topic; }

 private:
  TaskSpec spec_{"gap_detector", OnData{}, 30, -1, 0};
  perception::GapDetector& detector_;
  GapPoseParams params_;
  Eigen::Isometry3d T_WG_ = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d T_CB_ = Eigen::Isometry3d::Identity();
  FramePool& frames_;
  std::vector<Channel<msg::PoseMeasurement>*> out_;
  perception::GapDetection found_;
  uint64_t seq_ = 0;
  Stats stats_;
  Recorder::Topic<msg::PoseMeasurement>* rec_ = nullptr;
};

}  // namespace swiftlet::tasks
