// SPDX-License-Identifier: Apache-2.0
// Mission kit `hover`: take off, fly to a waypoint and hold it, land
#include "pipelines/mission/hover_mission.hpp"
#include "tasks/flight_config.hpp"
#include "tasks/mission_kit.hpp"

namespace swiftlet::tasks::kits {

extern const MissionKit hover;
const MissionKit hover{
    .name = "hover",
    .section = "hover",
    .summary = "take off, fly to a waypoint and hold it, land",
    .make_params = params_of<mission::HoverMissionParams>,
    .make = mission_from_params<mission::HoverMission, mission::HoverMissionParams>,
};

}  // namespace swiftlet::tasks::kits
