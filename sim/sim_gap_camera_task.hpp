// SPDX-License-Identifier: Apache-2.0
// The gap world's forward camera (sim only; camera-mode `gap` mission): renders the fisheye of
// gap_830g (CameraRenderer over the ground and the gap frame with its pattern) at the true
// vehicle pose, camera_rate_hz, into the frame pool the gap detector reads. Checked every
// millisecond so that frames keep their period at rates that do not divide the 1 kHz tick evenly
// (30 Hz: 33.3 ms).
#pragma once
#include <cstdint>

#include "core/channel.hpp"
#include "core/frame_pool.hpp"
#include "core/msg/state_estimate.hpp"
#include "core/task.hpp"
#include "core/msg/time.hpp"
#include "sim/faults.hpp"
#include "sim/render/camera_renderer.hpp"
#include "sim/render/scene.hpp"

namespace swiftlet::sim {

class SimGapCameraTask final : public Task {
 public:
  // faults: camera_drop / camera_blackout (nullptr: none).
  SimGapCameraTask(const Scene& scene, CameraRenderer& camera, Channel<msg::StateEstimate>& truth_in, FramePool& frames,
                   double camera_rate_hz, CameraFaults* faults = nullptr)
      : scene_(scene), camera_(camera), truth_in_(truth_in), frames_(frames), rate_hz_(camera_rate_hz), faults_(faults) {}
  const TaskSpec& spec() const override { return spec_; }
  void step(const Tick& tick) override;
  uint64_t frames_rendered() const { return rendered_; }

 private:
  TaskSpec spec_{.name = "sim_camera", .trigger = Periodic{kNsPerMs, 0}, .priority = 90, .world = true};
  const Scene& scene_;
  CameraRenderer& camera_;
  Channel<msg::StateEstimate>& truth_in_;
  FramePool& frames_;
  double rate_hz_;
  CameraFaults* faults_;
  int64_t t_first_ns_ = -1;
  uint64_t captures_ = 0;  // capture k at t_first + k / rate (no accumulated rounding)
  uint64_t rendered_ = 0;
  msg::StateEstimate truth_;
  bool have_truth_ = false;
};

}  // namespace swiftlet::sim
