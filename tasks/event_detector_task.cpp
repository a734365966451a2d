// SPDX-License-Identifier: Apache-2.0
#include "tasks/event_detector_task.hpp"

#include <algorithm>
#include <stdexcept>

#include "core/clock.hpp"
#include "pipelines/perception/event/obstacle_geometry.hpp"

namespace swiftlet::tasks {

EventDetectorTask::EventDetectorTask(const perception::EventDetectorParams& params,
                                     const perception::StereoMatchParams& stereo,
                                     std::span<const msg::CameraDescription> cameras, Inputs in,
                                     std::vector<Channel<msg::ObstacleDetection>*> out)
    : params_(params), stereo_(stereo), in_(in), out_(std::move(out)) {
  if (cameras.empty() || cameras.size() > kMaxCameras) throw std::runtime_error("event_detector: 1 or 2 cameras");
  n_cameras_ = static_cast<int>(cameras.size());
  for (int i = 0; i < n_cameras_; ++i) {
    if (in_.packets[static_cast<size_t>(i)] == nullptr) throw std::runtime_error("event_detector: camera without packets");
    cameras_[static_cast<size_t>(i)] = cameras[static_cast<size_t>(i)];
    detectors_[static_cast<size_t>(i)] =
        std::make_unique<perception::AsyncEventDetector>(params_, cameras_[static_cast<size_t>(i)], static_cast<uint8_t>(i));
    in_.packets[static_cast<size_t>(i)]->set_wakeup(&wakeup());  // real-time runtime: a packet wakes the task
  }
  // So does a gyro sample: the detector's attitude must follow the IMU through quiet spells
  // without events too, or the channel fills, the newest samples are lost and the first events
  // after the spell are warped by a rotation extrapolated over the whole gap.
  in_.imu.set_wakeup(&wakeup());
}

bool EventDetectorTask::has_input() const {
  if (!in_.imu.empty()) return true;
  for (int i = 0; i < n_cameras_; ++i) {
    if (!in_.packets[static_cast<size_t>(i)]->empty()) return true;
  }
  return false;
}

void EventDetectorTask::step(const Tick& tick) {
  // Gyro first: the packets' events are warped by the rotation up to their times (D.1).
  msg::ImuSample imu;
  while (in_.imu.pop(imu)) {
    for (int i = 0; i < n_cameras_; ++i) detectors_[static_cast<size_t>(i)]->add_imu(imu);
  }
  // The bottom camera first, so that a top packet of this wake-up meets the newest bottom detection.
  for (int i = n_cameras_ - 1; i >= 0; --i) {
    const auto c = static_cast<size_t>(i);
    while (in_.packets[c]->pop(packet_)) {
      if (packet_.camera != i) {
        ++stats_.wrong_camera;
        continue;
      }
      packet_.header.trace_id = next_trace_id_++;
      // The flow's latency counts from the packet's last event, not from its arrival here: wall_ns
      // is back-dated by the event's age now (runtime clock), so record_latency downstream gives
      // events→command in the lockstep and the real-time runtime alike.
      packet_.header.wall_ns = latency_clock_now_ns() - std::max<int64_t>(0, tick.now_ns - packet_.header.stamp_ns);
      trace_stage(stage_packet_, packet_.header.trace_id);
      ++stats_.packets;
      stats_.events += packet_.count;
      const int64_t t0 = monotonic_now_ns();
      msg::ObstacleDetection& d = detection_[c];
      detectors_[c]->process(packet_, d);
      stats_.process_ns.record(monotonic_now_ns() - t0);
      if (i == 1) {
        have_bottom_ = true;
        continue;
      }
      if (n_cameras_ == 2 && have_bottom_) {
        stats_.stereo_matches += static_cast<uint64_t>(
            perception::stereo_depth(d, detection_[1], cameras_[0], cameras_[1], stereo_, params_.max_depth_m));
      }
      d.header.stamp_ns = packet_.header.stamp_ns;
      continue_trace(d.header, packet_.header);
      trace_stage(stage_detection_, d.header.trace_id);
      ++stats_.detections;
      stats_.obstacles += d.count;
      out_.publish(tick.now_ns, d);
    }
  }
}

}  // namespace swiftlet::tasks
