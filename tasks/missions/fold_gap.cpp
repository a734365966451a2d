// SPDX-License-Identifier: Apache-2.0
// Mission kit `fold_gap`: fold to the morphology that fits a gap narrower than the vehicle, fly
// through, unfold and land (App. E.4.4); in camera mode the forward camera measures the gap
#include "pipelines/mission/fold_gap_mission.hpp"
#include "tasks/flight_config.hpp"
#include "tasks/mission_kit.hpp"
#include "tasks/missions/forced_morphology.hpp"

namespace swiftlet::tasks::kits {

constexpr const char* kFoldGapSections[] = {"gap", "gap_detector"};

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
          const bool camera = cfg.perception.mode == PerceptionParams::Mode::Camera;
          return std::make_unique<mission::FoldGapMission>(
              p, cfg.gap, cfg.vehicle, forced ? &*forced : nullptr, mission::FoldGapMission::End::Land,
              camera ? mission::FoldGapMission::Gap::Sighted : mission::FoldGapMission::Gap::Known);
        },
    .needs =
        [](const FlightConfig& cfg) {
          return MissionNeeds{.gap_sightings = cfg.perception.mode == PerceptionParams::Mode::Camera, .folding = true};
        },
    .camera_perception = true,
    .sections = kFoldGapSections,
};

}  // namespace swiftlet::tasks::kits
