// SPDX-License-Identifier: Apache-2.0
// event_detector, on data (DESIGN §3's asynchronous per-event detector, App. D): woken by every
// event packet (~1 ms of events from the driver) and every gyro sample, it hands the gyro samples
// that arrived and then
// the packet to its camera's perception::AsyncEventDetector (per event O(1): D.1–D.3 kept up to
// date incrementally; per packet the stages D.4–D.10) and publishes the detection of the window
// ending at the packet's last event. Mono: one camera. Vertical stereo rig (D.3.3): camera 0 (top)
// publishes, its obstacles taking their depth from camera 1's newest detection (D.8–D.9); camera
// 1's packets only update that detection.
//
// A packet starts a trace flow here (its own id space, kEventTraceBase + n, apart from sensor_io's
// IMU and pose ids) that goes on to the avoidance command it causes; wall_ns is stamped at entry
// for the latency clock. Nothing allocates in step().
#pragma once
#include <array>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "core/channel.hpp"
#include "core/histogram.hpp"
#include "core/msg/camera.hpp"
#include "core/msg/event.hpp"
#include "core/msg/imu_sample.hpp"
#include "core/msg/obstacle_detection.hpp"
#include "core/publisher.hpp"
#include "core/task.hpp"
#include "pipelines/perception/event/async_event_detector.hpp"
#include "pipelines/perception/event/event_detector_params.hpp"

namespace swiftlet::tasks {

inline constexpr uint64_t kEventTraceBase = uint64_t{1} << 40;

class EventDetectorTask final : public Task {
 public:
  static constexpr int kMaxCameras = 2;
  struct Inputs {
    std::array<Channel<msg::EventPacket>*, kMaxCameras> packets{};  // [0] mono or top, [1] bottom or null
    Channel<msg::ImuSample>& imu;
  };
  struct Stats {
    uint64_t packets = 0;
    uint64_t events = 0;
    uint64_t detections = 0;       // published (one per camera-0 packet)
    uint64_t obstacles = 0;        // obstacles in them
    uint64_t stereo_matches = 0;
    uint64_t wrong_camera = 0;     // packets whose camera id did not match their channel (dropped)
    Histogram process_ns;          // add_events + detect per packet
  };
  // cameras[i] describes the camera whose packets arrive on in.packets[i].
  EventDetectorTask(const perception::EventDetectorParams& params, const perception::StereoMatchParams& stereo,
                    std::span<const msg::CameraDescription> cameras, Inputs in,
                    std::vector<Channel<msg::ObstacleDetection>*> out);
  const TaskSpec& spec() const override { return spec_; }
  bool has_input() const override;
  void step(const Tick& tick) override;
  int cameras() const { return n_cameras_; }
  const Stats& stats() const { return stats_; }

 private:
  TaskSpec spec_{.name = "event_detector", .trigger = OnData{}, .priority = 85};
  perception::EventDetectorParams params_;
  perception::StereoMatchParams stereo_;
  std::array<msg::CameraDescription, kMaxCameras> cameras_{};
  int n_cameras_ = 0;
  Inputs in_;
  std::array<std::unique_ptr<perception::AsyncEventDetector>, kMaxCameras> detectors_;
  Publisher<msg::ObstacleDetection> out_;
  msg::EventPacket packet_;
  std::array<msg::ObstacleDetection, kMaxCameras> detection_{};
  bool have_bottom_ = false;
  uint64_t next_trace_id_ = kEventTraceBase;
  const uint16_t stage_packet_ = trace_name("event_packet");
  const uint16_t stage_detection_ = trace_name("obstacle_detection");
  Stats stats_;
};

}  // namespace swiftlet::tasks
