// SPDX-License-Identifier: Apache-2.0
// Mission kit `fold_gap`: fold to the morphology that fits a gap narrower than the vehicle, fly
// through, unfold and land (App. E.4.4)
#include "pipelines/mission/fold_gap_mission.hpp"
#include "tasks/flight_config.hpp"
#include "tasks/mission_kit.hpp"
#include "tasks/missions/forced_morphology.hpp"

namespace swiftlet::tasks::kits {

constexpr const char* kFoldGapSections[] = {"gap"};

extern const MissionKit fold_gap;
const MissionKit fold_gap{
    .name = "fold_gap",
    .section = "fold_gap",
    .summary = "choose the morphology that fits a gap narrower than the vehicle, fold, fly through it, land (App. E)",
    .make_params = params_of<mission::FoldGapMissionParams>,
    .make =
        [](const FlightConfig& cfg) -> std::unique_ptr<mission::Mission> {
          const auto& p = cfg.mission_as<mission::FoldGapMissionParams>();
          const auto forced = forced_morphology(p.force_morphology, cfg.vehicle);
          return std::make_unique<mission::FoldGapMission>(p, cfg.gap, cfg.vehicle, forced ? &*forced : nullptr);
        },
    .needs = [](const FlightConfig&) { return MissionNeeds{.folding = true}; },
    .sections = kFoldGapSections,
};

}  // namespace swiftlet::tasks::kits
