// SPDX-License-Identifier: Apache-2.0
// The landing world's sensors (sim only), 100 Hz: moves the pad along its path (PlatformPath),
// renders the down camera (CameraRenderer, 20 Hz, the thesis' detection rate F.2.2) at the true
// vehicle pose into the frame pool the tag detector reads, and samples the rangefinder onto its
// channel. The camera frame is stamped with its capture time (the render is instantaneous).
#pragma once
#include <cstdint>

#include "core/channel.hpp"
#include "core/frame_pool.hpp"
#include "core/msg/range_sample.hpp"
#include "core/msg/state_estimate.hpp"
#include "core/task.hpp"
#include "sim/faults.hpp"
#include "core/msg/time.hpp"
#include "sim/platform_path.hpp"
#include "sim/rangefinder.hpp"
#include "sim/render/camera_renderer.hpp"
#include "sim/render/scene.hpp"

namespace swiftlet::sim {

class SimLandingSensorsTask final : public Task {
 public:
  struct World {
    Scene& scene;
    int pad_plane;
    double pad_size_m;
    const PlatformPath& platform;
    CameraRenderer& camera;
    Rangefinder& rangefinder;
  };
  struct Channels {
    Channel<msg::StateEstimate>& truth_in;
    FramePool& frames;
    Channel<msg::RangeSample>& range_out;
  };
  // A forced detection gap (fault injection): no frame is published for gap_s, starting after_s
  // after the first frame that had the pad in view. gap_s = 0: none.
  struct Blackout {
    double gap_s = 0.0;
    double after_s = 0.0;
  };
  // faults: camera_drop / camera_blackout (nullptr: none).
  SimLandingSensorsTask(World world, Channels ch, double camera_rate_hz, Blackout blackout,
                        CameraFaults* faults = nullptr)
      : world_(world), ch_(ch), camera_period_ns_(s_to_ns(1.0 / camera_rate_hz)), blackout_(blackout), faults_(faults) {}
  const TaskSpec& spec() const override { return spec_; }
  void step(const Tick& tick) override;
  uint64_t frames_rendered() const { return frames_; }
  uint64_t frames_blacked_out() const { return blacked_out_; }

 private:
  TaskSpec spec_{.name = "sim_sensors", .trigger = Periodic{10 * kNsPerMs, 0}, .priority = 90, .world = true};
  World world_;
  Channels ch_;
  int64_t camera_period_ns_;
  int64_t next_frame_ns_ = 0;
  uint64_t frames_ = 0;
  uint64_t frame_seq_ = 0;
  Blackout blackout_;
  CameraFaults* faults_;
  int64_t first_in_view_ns_ = -1;
  uint64_t blacked_out_ = 0;
  msg::StateEstimate truth_;
  bool have_truth_ = false;
};

}  // namespace swiftlet::sim
