// SPDX-License-Identifier: Apache-2.0
// Mission kit `tour`: take off, fold through a gap narrower than the vehicle, unfold, explore for
// the moving platform, track it and land on it — one state machine over every mode (issue 09).
#include "pipelines/mission/tour_mission.hpp"
#include "tasks/flight_config.hpp"
#include "tasks/mission_kit.hpp"
#include "tasks/missions/forced_morphology.hpp"

namespace swiftlet::tasks::kits {

constexpr const char* kTourSections[] = {"gap", "tag_detector", "tag_pose"};

extern const MissionKit tour;
const MissionKit tour{
    .name = "tour",
    .section = "tour",
    .summary = "fold through a gap, unfold, find the moving platform and land on it: every mode in one flight (App. E, F)",
    .make_params = params_of<mission::TourMissionParams>,
    .make =
        [](const FlightConfig& cfg) -> std::unique_ptr<mission::Mission> {
          const auto& p = cfg.mission_as<mission::TourMissionParams>();
          const auto forced = forced_morphology(p.fold_gap.force_morphology, cfg.vehicle);
          return std::make_unique<mission::TourMission>(p, cfg.gap, cfg.vehicle, forced ? &*forced : nullptr);
        },
    .needs = [](const FlightConfig&) { return MissionNeeds{.tag_detector = true, .rangefinder = true, .folding = true}; },
    .sections = kTourSections,
};

}  // namespace swiftlet::tasks::kits
