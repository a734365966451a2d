// SPDX-License-Identifier: Apache-2.0
// World of `gap` (App. A): the inclined gap frame checked against the vehicle's propellers and
// body; in camera mode also the textured ground and the frame's band pattern (Fig. A.1), rendered
// by the forward fisheye at perception.camera_rate_hz into the gap detector's frame pool.
#include "core/frame_pool.hpp"
#include "sim/missions/sim_kit.hpp"
#include "sim/render/camera_renderer.hpp"
#include "sim/render/gap_pattern.hpp"
#include "sim/render/surfaces.hpp"
#include "sim/scene_markers.hpp"
#include "sim/scorers/gap_scorer_task.hpp"
#include "sim/sim_gap_camera_task.hpp"

namespace swiftlet::sim {

namespace {

class GapWorld final : public MissionWorld {
 public:
  GapWorld(const SimConfig& cfg, uint64_t seed)
      : cfg_(cfg), seed_(seed), camera_mode_(cfg.flight.perception.mode == tasks::PerceptionParams::Mode::Camera) {}
  bool needs_truth() const override { return camera_mode_; }
  void bind(WorldContext& ctx) override {
    if (!camera_mode_) return;
    const auto& camera = cfg_.vehicle().camera;
    sim::add_ground(scene_, cfg_.ground);
    sim::add_gap_frame(scene_, cfg_.flight.gap);
    camera_ = std::make_unique<CameraRenderer>(camera, cfg_.render, stream_seed(seed_, 3));
    frames_ = std::make_unique<FramePool>(camera.width_px, camera.height_px);
    camera_task_ = std::make_unique<SimGapCameraTask>(scene_, *camera_, *ctx.truth_sensors, *frames_,
                                                      cfg_.flight.perception.camera_rate_hz,
                                                      ctx.faults != nullptr ? &ctx.faults->camera() : nullptr);
    gap_pose_ = &ctx.channels.make<msg::PoseMeasurement>("gap_detector->scorer", 16);
    ctx.bindings.frames = frames_.get();
    ctx.bindings.gap_pose_observer = gap_pose_;
  }
  void add_to(RuntimeBase& runtime) override {
    if (camera_task_) runtime.add(*camera_task_);
  }
  nlohmann::json scene() const override { return gap_scene(cfg_.flight.gap); }
  std::unique_ptr<ScorerTask> make_scorer(ScorerContext& ctx) override {
    return std::make_unique<GapScorerTask>(GapScorerTask::Inputs{ctx.truth, ctx.reference, ctx.status, gap_pose_},
                                           cfg_.flight.gap, cfg_.vehicle(), s_to_ns(cfg_.duration_s), ctx.stop,
                                           camera_mode_ ? cfg_.flight.perception.camera_rate_hz : 0.0);
  }

 private:
  const SimConfig& cfg_;
  uint64_t seed_;
  bool camera_mode_;
  Scene scene_;
  std::unique_ptr<CameraRenderer> camera_;
  std::unique_ptr<FramePool> frames_;
  std::unique_ptr<SimGapCameraTask> camera_task_;
  Channel<msg::PoseMeasurement>* gap_pose_ = nullptr;
};

}  // namespace

namespace kits {
extern const SimKit gap;
constexpr const char* kGapSections[] = {"ground", "render"};
const SimKit gap{"gap",
                 [](SimConfig& cfg, uint64_t seed) -> std::unique_ptr<MissionWorld> {
                   return std::make_unique<GapWorld>(cfg, seed);
                 },
                 &GapScorerTask::metric_docs, kGapSections};
}  // namespace kits

}  // namespace swiftlet::sim
