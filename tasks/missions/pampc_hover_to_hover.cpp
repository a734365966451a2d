// SPDX-License-Identifier: Apache-2.0
// Mission kit `pampc_hover_to_hover`: a pose jump at equal height, looking at a point of interest (B.5.2)
#include "pipelines/mission/pampc_hover_to_hover_mission.hpp"
#include "tasks/flight_config.hpp"
#include "tasks/mission_kit.hpp"

namespace swiftlet::tasks::kits {

extern const MissionKit pampc_hover_to_hover;
const MissionKit pampc_hover_to_hover{
    .name = "pampc_hover_to_hover",
    .section = "hover_to_hover",
    .summary = "a pose jump at equal height, looking at a point of interest (B.5.2)",
    .make_params = params_of<mission::PampcHoverToHoverParams>,
    .make = mission_from_params<mission::PampcHoverToHoverMission, mission::PampcHoverToHoverParams>,
};

}  // namespace swiftlet::tasks::kits
