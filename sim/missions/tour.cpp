// SPDX-License-Identifier: Apache-2.0
// World of `tour`: landing's (ground, the pad on its moving platform, down camera, rangefinder)
// with the gap's frame standing between the start and the platform's area; the frame is rendered
// too (the down camera passes over it) and checked against the propellers and body at the arms'
// true angles.
#include <stdexcept>

#include "sim/missions/landing_world.hpp"
#include "sim/render/gap_pattern.hpp"
#include "sim/scorers/tour_scorer_task.hpp"

namespace swiftlet::sim {

namespace {

class TourWorld final : public LandingWorld {
 public:
  TourWorld(SimConfig& cfg, uint64_t seed) : LandingWorld(cfg, seed) { sim::add_gap_frame(scene_, cfg.flight.gap); }
  nlohmann::json scene() const override {
    nlohmann::json s = LandingWorld::scene();
    for (auto& e : gap_scene(cfg_.flight.gap)["entities"]) s["entities"].push_back(e);
    return s;
  }
  std::unique_ptr<ScorerTask> make_scorer(ScorerContext& ctx) override {
    const auto* mission = dynamic_cast<const mission::TourMission*>(&ctx.flight.mission_logic());
    if (mission == nullptr || ctx.plant == nullptr) throw std::logic_error("tour world without its mission or plant");
    return std::make_unique<TourScorerTask>(
        TourScorerTask::Inputs{ctx.truth, ctx.status, *detections_},
        TourScorerTask::World{cfg_.flight.gap, cfg_.vehicle(), *ctx.plant, *platform_, cfg_.landing_sim.touchdown_tol_m},
        *mission, s_to_ns(cfg_.duration_s), ctx.stop, &ctx.flight.rate_loop());
  }
};

}  // namespace

namespace kits {
extern const SimKit tour;
constexpr const char* kTourSections[] = {"platform", "pad", "ground", "rangefinder", "render", "landing_sim", "fault"};
const SimKit tour{"tour",
                  [](SimConfig& cfg, uint64_t seed) -> std::unique_ptr<MissionWorld> {
                    return std::make_unique<TourWorld>(cfg, seed);
                  },
                  &TourScorerTask::metric_docs, kTourSections};
}  // namespace kits

}  // namespace swiftlet::sim
