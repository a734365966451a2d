// SPDX-License-Identifier: Apache-2.0
// Worlds of the PAMPC experiments (B.5.2): rooms whose features the simulated VIO tracks — the
// circle's point of interest, the hover-to-hover target, the two light spots behind and beside
// the darkness mission's wall — plus the textured take-off pad. Scored on visibility, image
// error, tracking error and VIO health while in Track.
#include "pipelines/mission/pampc_circle_mission.hpp"
#include "pipelines/mission/pampc_darkness_mission.hpp"
#include "pipelines/mission/pampc_hover_to_hover_mission.hpp"
#include "sim/missions/sim_kit.hpp"
#include "sim/scorers/pampc_scorer_task.hpp"

namespace swiftlet::sim {

namespace {

// A room: what the VIO can track and how the run is judged.
struct PampcRoom {
  LandmarkWorld landmarks;
  double nominal_speed_mps = -1.0;  // < 0: report the peak true speed
  double extra_deviation_m = 0.0;   // a step reference starts as far away as the jump is long
};

class PampcWorld final : public MissionWorld {
 public:
  PampcWorld(const SimConfig& cfg, PampcRoom room) : cfg_(cfg), room_(std::move(room)) {
    if (cfg_.vio.takeoff_pad_ahead_m > 0.0) {
      room_.landmarks.add_landmark(takeoff_pad_W(cfg_.plant.p0_W, cfg_.plant.yaw0_rad, cfg_.vio.takeoff_pad_ahead_m));
    }
  }
  LandmarkWorld vio_world() const override { return room_.landmarks; }
  std::unique_ptr<ScorerTask> make_scorer(ScorerContext& ctx) override {
    PampcScorerTask::Setup setup;
    setup.camera = cfg_.vehicle().camera;
    setup.world = room_.landmarks;
    setup.min_depth_m = cfg_.vio.landmark_min_depth_m;
    setup.nominal_speed_mps = room_.nominal_speed_mps;
    setup.max_deviation_m += room_.extra_deviation_m;
    setup.time_limit_ns = s_to_ns(cfg_.duration_s);
    return std::make_unique<PampcScorerTask>(PampcScorerTask::Inputs{ctx.truth, ctx.reference, ctx.status}, setup,
                                             &ctx.pose_sensor, ctx.flight.mpc(), ctx.stop);
  }

 private:
  const SimConfig& cfg_;
  PampcRoom room_;
};

}  // namespace

namespace kits {

extern const SimKit pampc_circle;
const SimKit pampc_circle{"pampc_circle", [](SimConfig& cfg, uint64_t) -> std::unique_ptr<MissionWorld> {
  const auto& p = cfg.flight.mission_as<mission::PampcCircleParams>();
  PampcRoom room;
  room.landmarks.add_landmark(p.poi_W);
  room.nominal_speed_mps = p.speed_mps;
  return std::make_unique<PampcWorld>(cfg, std::move(room));
}, &PampcScorerTask::metric_docs};

extern const SimKit pampc_hover_to_hover;
const SimKit pampc_hover_to_hover{"pampc_hover_to_hover", [](SimConfig& cfg, uint64_t) -> std::unique_ptr<MissionWorld> {
  const auto& p = cfg.flight.mission_as<mission::PampcHoverToHoverParams>();
  PampcRoom room;
  room.landmarks.add_landmark(p.poi_W);
  room.extra_deviation_m = (p.p2_W - p.p1_W).norm();
  return std::make_unique<PampcWorld>(cfg, std::move(room));
}, &PampcScorerTask::metric_docs};

extern const SimKit pampc_darkness;
const SimKit pampc_darkness{"pampc_darkness", [](SimConfig& cfg, uint64_t) -> std::unique_ptr<MissionWorld> {
  const auto& p = cfg.flight.mission_as<mission::PampcDarknessParams>();
  PampcRoom room;
  room.landmarks.add_landmark(p.spot_a_W);
  room.landmarks.add_landmark(p.spot_b_W);
  if (p.wall_height_m > 0.0) room.landmarks.add_wall(Wall{p.wall_from_W, p.wall_to_W, p.wall_height_m});
  room.nominal_speed_mps = p.speed_mps;
  return std::make_unique<PampcWorld>(cfg, std::move(room));
}, &PampcScorerTask::metric_docs};

}  // namespace kits

}  // namespace swiftlet::sim
