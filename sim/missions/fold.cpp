// SPDX-License-Identifier: Apache-2.0
// Worlds of `fold_hover`, `fold_circle` and `fold_gap`: an empty room (with the gap's frame for
// fold_gap); the scorers watch the mission's arm targets and score each morphology's hold (Table
// E.1), the circle flown while folding, or the passage through the gap at the arms' true angles.
// fold_gap in camera mode also renders the textured ground and the frame's pattern in the
// vehicle's forward camera at perception.camera_rate_hz, into the gap detector's frame pool.
#include <stdexcept>

#include "core/frame_pool.hpp"
#include "sim/render/camera_renderer.hpp"
#include "sim/render/gap_pattern.hpp"
#include "sim/render/surfaces.hpp"
#include "sim/sim_gap_camera_task.hpp"

#include "sim/missions/sim_kit.hpp"
#include "pipelines/mission/fold_circle_mission.hpp"
#include "pipelines/mission/fold_gap_mission.hpp"
#include "sim/scorers/fold_gap_scorer_task.hpp"
#include "sim/scorers/fold_circle_scorer_task.hpp"
#include "sim/scorers/fold_scorer_task.hpp"

namespace swiftlet::sim {

namespace {

// An empty room whose scorer observes the mission's arm targets.
class FoldWorld : public MissionWorld {
 public:
  explicit FoldWorld(const SimConfig& cfg) : cfg_(cfg) {}
  void bind(WorldContext& ctx) override {
    arm_target_ = &ctx.channels.make<msg::ArmCommand>("mission->scorer.arms", 64);
    ctx.bindings.arm_target_observer = arm_target_;
  }

 protected:
  const SimConfig& cfg_;
  Channel<msg::ArmCommand>* arm_target_ = nullptr;
};

class FoldHoverWorld final : public FoldWorld {
 public:
  using FoldWorld::FoldWorld;
  std::unique_ptr<ScorerTask> make_scorer(ScorerContext& ctx) override {
    const auto* mission = dynamic_cast<const mission::FoldHoverMission*>(&ctx.flight.mission_logic());
    if (mission == nullptr) throw std::logic_error("fold_hover world without the fold_hover mission");
    return std::make_unique<FoldScorerTask>(
        FoldScorerTask::Inputs{ctx.truth, ctx.reference, ctx.status, *arm_target_}, mission->phases(),
        cfg_.vehicle().theta_rad, s_to_ns(cfg_.duration_s), ctx.stop, &ctx.flight.rate_loop());
  }
};

class FoldCircleWorld final : public FoldWorld {
 public:
  using FoldWorld::FoldWorld;
  std::unique_ptr<ScorerTask> make_scorer(ScorerContext& ctx) override {
    const auto* mission = dynamic_cast<const mission::FoldCircleMission*>(&ctx.flight.mission_logic());
    if (mission == nullptr) throw std::logic_error("fold_circle world without the fold_circle mission");
    return std::make_unique<FoldCircleScorerTask>(
        FoldCircleScorerTask::Inputs{ctx.truth, ctx.reference, ctx.status, *arm_target_}, mission->params().circle,
        cfg_.vehicle().theta_rad, static_cast<int>(mission->phases().size()) + 1, s_to_ns(cfg_.duration_s), ctx.stop,
        &ctx.flight.rate_loop());
  }
};

class FoldGapWorld final : public MissionWorld {
 public:
  FoldGapWorld(const SimConfig& cfg, uint64_t seed)
      : cfg_(cfg), seed_(seed), camera_mode_(cfg.flight.perception.mode == tasks::PerceptionParams::Mode::Camera),
        gap_(cfg.gap_truth.applied_to(cfg.flight.gap)) {}
  bool needs_truth() const override { return camera_mode_; }
  void bind(WorldContext& ctx) override {
    if (!camera_mode_) return;
    const auto& camera = cfg_.flight.frames_camera();
    sim::add_ground(scene_, cfg_.ground);
    sim::add_gap_frame(scene_, gap_);
    camera_ = std::make_unique<CameraRenderer>(camera, cfg_.render, stream_seed(seed_, 3));
    frames_ = std::make_unique<FramePool>(camera.width_px, camera.height_px);
    camera_task_ = std::make_unique<SimGapCameraTask>(scene_, *camera_, *ctx.truth_sensors, *frames_,
                                                      cfg_.flight.perception.camera_rate_hz,
                                                      ctx.faults != nullptr ? &ctx.faults->camera() : nullptr);
    ctx.bindings.frames = frames_.get();
  }
  void add_to(RuntimeBase& runtime) override {
    if (camera_task_) runtime.add(*camera_task_);
  }
  std::unique_ptr<ScorerTask> make_scorer(ScorerContext& ctx) override {
    const auto* mission = dynamic_cast<const mission::FoldGapMission*>(&ctx.flight.mission_logic());
    if (mission == nullptr || ctx.plant == nullptr) throw std::logic_error("fold_gap world without its mission or plant");
    return std::make_unique<FoldGapScorerTask>(FoldGapScorerTask::Inputs{ctx.truth, ctx.status}, gap_,
                                               cfg_.vehicle(), *ctx.plant, *mission, s_to_ns(cfg_.duration_s), ctx.stop,
                                               &ctx.flight.rate_loop());
  }
  bool observes_reference() const override { return false; }
  nlohmann::json scene() const override { return gap_scene(gap_); }

 private:
  const SimConfig& cfg_;
  uint64_t seed_;
  bool camera_mode_;
  msg::GapDescription gap_;  // the world's: gap.* moved by gap_truth.*
  Scene scene_;
  std::unique_ptr<CameraRenderer> camera_;
  std::unique_ptr<FramePool> frames_;
  std::unique_ptr<SimGapCameraTask> camera_task_;
};

}  // namespace

namespace kits {
extern const SimKit fold_hover;
const SimKit fold_hover{"fold_hover", [](SimConfig& cfg, uint64_t) -> std::unique_ptr<MissionWorld> {
                          return std::make_unique<FoldHoverWorld>(cfg);
                        },
                        &FoldScorerTask::metric_docs};
extern const SimKit fold_circle;
const SimKit fold_circle{"fold_circle", [](SimConfig& cfg, uint64_t) -> std::unique_ptr<MissionWorld> {
                           return std::make_unique<FoldCircleWorld>(cfg);
                         },
                         &FoldCircleScorerTask::metric_docs};
extern const SimKit fold_gap;
constexpr const char* kFoldGapSections[] = {"ground", "render", "gap_truth"};
const SimKit fold_gap{"fold_gap", [](SimConfig& cfg, uint64_t seed) -> std::unique_ptr<MissionWorld> {
                        return std::make_unique<FoldGapWorld>(cfg, seed);
                      },
                      &FoldGapScorerTask::metric_docs, kFoldGapSections};
}  // namespace kits

}  // namespace swiftlet::sim
