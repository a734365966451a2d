// SPDX-License-Identifier: Apache-2.0
// Mission kit `landing`: explore, detect and track the moving pad, land on it (App. F)
#include "pipelines/mission/landing_mission.hpp"
#include "tasks/flight_config.hpp"
#include "tasks/mission_kit.hpp"

namespace swiftlet::tasks::kits {

constexpr const char* kSections[] = {"tag_detector", "tag_pose"};

extern const MissionKit landing;
const MissionKit landing{
    .name = "landing",
    .section = "landing",
    .summary = "explore, detect and track the moving pad, land on it (App. F)",
    .make_params = params_of<mission::LandingMissionParams>,
    .make = mission_from_params<mission::LandingMission, mission::LandingMissionParams>,
    .needs = [](const FlightConfig&) { return MissionNeeds{.tag_detector = true, .rangefinder = true}; },
    .sections = kSections,
};

}  // namespace swiftlet::tasks::kits
