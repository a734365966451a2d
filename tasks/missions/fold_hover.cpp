// SPDX-License-Identifier: Apache-2.0
// Mission kit `fold_hover`: hover in each morphology of a sequence, folding and unfolding in the
// air between them (App. E, Table E.1)
#include "pipelines/mission/fold_hover_mission.hpp"
#include "tasks/flight_config.hpp"
#include "tasks/mission_kit.hpp"
#include "tasks/missions/fold_sequence.hpp"

namespace swiftlet::tasks::kits {

extern const MissionKit fold_hover;
const MissionKit fold_hover{
    .name = "fold_hover",
    .section = "fold_hover",
    .summary = "hover in X, T, H, O and a random morphology, folding in the air between them (App. E)",
    .make_params = params_of<mission::FoldHoverMissionParams>,
    .make =
        [](const FlightConfig& cfg) -> std::unique_ptr<mission::Mission> {
          const auto& p = cfg.mission_as<mission::FoldHoverMissionParams>();
          return std::make_unique<mission::FoldHoverMission>(p, fold_phases(cfg, p.sequence, "fold_hover.sequence"),
                                                             cfg.vehicle.theta_rad);
        },
    .needs = [](const FlightConfig&) { return MissionNeeds{.folding = true}; },
};

}  // namespace swiftlet::tasks::kits
