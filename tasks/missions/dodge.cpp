// SPDX-License-Identifier: Apache-2.0
// Mission kit `dodge`: hover or fly to a goal while objects are thrown at the vehicle; the event
// camera sees them and the avoidance dodges them (App. D)
#include "pipelines/mission/dodge_mission.hpp"
#include "tasks/flight_config.hpp"
#include "tasks/mission_kit.hpp"

namespace swiftlet::tasks::kits {

constexpr const char* kSections[] = {"event_detector", "stereo_match", "avoidance"};

extern const MissionKit dodge;
const MissionKit dodge{
    .name = "dodge",
    .section = "dodge",
    .summary = "hover or fly to a goal and dodge objects thrown at the vehicle, seen by the event camera (App. D)",
    .make_params = params_of<mission::DodgeMissionParams>,
    .make = mission_from_params<mission::DodgeMission, mission::DodgeMissionParams>,
    .needs =
        [](const FlightConfig& cfg) {
          return MissionNeeds{.event_detector = true,
                              .avoidance = cfg.mission_as<mission::DodgeMissionParams>().enabled};
        },
    .sections = kSections,
};

}  // namespace swiftlet::tasks::kits
