// SPDX-License-Identifier: Apache-2.0
// World of `landing` (App. F): textured ground and the pad (nested AprilTags) on a platform
// driving a line, circle or figure-eight, the down camera rendering it at landing_sim.camera_rate_hz
// and the rangefinder, optionally blacked out (fault.detection_gap_s). Scored on the touch-down.
// `tour` flies in it too, with a gap frame added (sim/missions/tour.cpp).
#pragma once
#include <memory>

#include "core/frame_pool.hpp"
#include "drivers/channel_drivers.hpp"
#include "sim/missions/sim_kit.hpp"
#include "sim/platform_path.hpp"
#include "sim/rangefinder.hpp"
#include "sim/render/camera_renderer.hpp"
#include "sim/render/surfaces.hpp"
#include "sim/render/tag_texture.hpp"
#include "sim/scene_markers.hpp"
#include "sim/sim_landing_sensors_task.hpp"

namespace swiftlet::sim {

class LandingWorld : public MissionWorld {
 public:
  // The pad's tags define what the onboard tag pose expects (onboard: configure tag_pose for the
  // printed pad); each seed jitters the platform's start and heading.
  LandingWorld(SimConfig& cfg, uint64_t seed);
  bool needs_truth() const override { return true; }
  bool observes_reference() const override { return false; }  // the scorer reads no references
  void bind(WorldContext& ctx) override;
  void add_to(RuntimeBase& runtime) override { runtime.add(*sensors_); }
  nlohmann::json scene() const override { return platform_path_scene(*platform_, cfg_.duration_s); }
  size_t moving_objects(int64_t t_ns, std::span<SceneObjectPose> out) const override;
  std::unique_ptr<ScorerTask> make_scorer(ScorerContext& ctx) override;

 protected:
  const SimConfig& cfg_;
  Scene scene_;
  LandingPad pad_;
  std::unique_ptr<PlatformPath> platform_;
  std::unique_ptr<CameraRenderer> camera_;
  std::unique_ptr<Rangefinder> rangefinder_;
  std::unique_ptr<FramePool> frames_;
  std::unique_ptr<drivers::ChannelRangeSource> range_source_;
  std::unique_ptr<SimLandingSensorsTask> sensors_;
  Channel<msg::TargetDetection>* detections_ = nullptr;
};

}  // namespace swiftlet::sim
