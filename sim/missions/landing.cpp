// SPDX-License-Identifier: Apache-2.0
#include "sim/missions/landing_world.hpp"
#include "sim/scorers/landing_scorer_task.hpp"

namespace swiftlet::sim {

LandingWorld::LandingWorld(SimConfig& cfg, uint64_t seed) : cfg_(cfg) {
  sim::add_ground(scene_, cfg.ground);
  pad_ = sim::add_landing_pad(scene_, cfg.pad);
  auto& tag_pose = cfg.flight.tag_pose;
  tag_pose.tag_size_m = pad_.outer.size_m;
  tag_pose.nested_tag_id = pad_.inner.id;
  tag_pose.nested_tag_size_m = pad_.inner.size_m > 0.0 ? pad_.inner.size_m : tag_pose.nested_tag_size_m;
  cfg.platform = sim::randomized(cfg.platform, stream_seed(seed, 5));
  platform_ = std::make_unique<PlatformPath>(cfg.platform);
  camera_ = std::make_unique<CameraRenderer>(cfg.vehicle().camera, cfg.render, stream_seed(seed, 3));
  rangefinder_ = std::make_unique<Rangefinder>(cfg.rangefinder, stream_seed(seed, 4));
  frames_ = std::make_unique<FramePool>(cfg.vehicle().camera.width_px, cfg.vehicle().camera.height_px);
}

void LandingWorld::bind(WorldContext& ctx) {
  auto& range = ctx.channels.make<msg::RangeSample>("sim_sensors->sensor_io.range", 32);
  range_source_ = std::make_unique<drivers::ChannelRangeSource>(range);
  sensors_ = std::make_unique<SimLandingSensorsTask>(
      SimLandingSensorsTask::World{scene_, pad_.plane, cfg_.pad.size_m, *platform_, *camera_, *rangefinder_},
      SimLandingSensorsTask::Channels{*ctx.truth_sensors, *frames_, range}, cfg_.landing_sim.camera_rate_hz,
      SimLandingSensorsTask::Blackout{cfg_.fault.detection_gap_s, cfg_.fault.detection_gap_after_s},
      ctx.faults != nullptr ? &ctx.faults->camera() : nullptr);
  detections_ = &ctx.channels.make<msg::TargetDetection>("tag_detector->scorer", 16);
  ctx.bindings.frames = frames_.get();
  ctx.bindings.range = range_source_.get();
  ctx.bindings.detection_observer = detections_;
}

size_t LandingWorld::moving_objects(int64_t t_ns, std::span<SceneObjectPose> out) const {
  if (out.empty()) return 0;
  out[0] = pad_object(*platform_, cfg_.pad.size_m, ns_to_s(t_ns));
  return 1;
}

std::unique_ptr<ScorerTask> LandingWorld::make_scorer(ScorerContext& ctx) {
  auto scorer = std::make_unique<LandingScorerTask>(LandingScorerTask::Inputs{ctx.truth, ctx.status, *detections_},
                                                    *platform_, cfg_.landing_sim.camera_rate_hz,
                                                    cfg_.landing_sim.touchdown_tol_m, s_to_ns(cfg_.duration_s), ctx.stop);
  scorer->observe_blackout(sensors_.get());
  return scorer;
}

namespace kits {
extern const SimKit landing;
constexpr const char* kLandingSections[] = {"platform", "pad", "ground", "rangefinder", "render", "landing_sim", "fault"};
const SimKit landing{"landing",
                     [](SimConfig& cfg, uint64_t seed) -> std::unique_ptr<MissionWorld> {
                       return std::make_unique<LandingWorld>(cfg, seed);
                     },
                     &LandingScorerTask::metric_docs, kLandingSections};
}  // namespace kits

}  // namespace swiftlet::sim
