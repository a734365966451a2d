// SPDX-License-Identifier: Apache-2.0
// Mission kit `fold_circle`: laps of a circle at 2 m/s, folding X → T → H → O while flying (E.4.3)
#include "pipelines/mission/fold_circle_mission.hpp"
#include "tasks/flight_config.hpp"
#include "tasks/mission_kit.hpp"
#include "tasks/missions/fold_sequence.hpp"

namespace swiftlet::tasks::kits {

extern const MissionKit fold_circle;
const MissionKit fold_circle{
    .name = "fold_circle",
    .section = "fold_circle",
    .summary = "laps of a circle at 2 m/s, folding X, T, H, O while flying (App. E)",
    .make_params = params_of<mission::FoldCircleMissionParams>,
    .make =
        [](const FlightConfig& cfg) -> std::unique_ptr<mission::Mission> {
          const auto& p = cfg.mission_as<mission::FoldCircleMissionParams>();
          return std::make_unique<mission::FoldCircleMission>(p, fold_phases(cfg, p.sequence, "fold_circle.sequence"),
                                                              cfg.vehicle.theta_rad);
        },
    .needs = [](const FlightConfig&) { return MissionNeeds{.folding = true}; },
};

}  // namespace swiftlet::tasks::kits
