// SPDX-License-Identifier: Apache-2.0
// Mission kit `pampc_circle`: circle a point of interest with the perception-aware MPC (B.5.2)
#include "pipelines/mission/pampc_circle_mission.hpp"
#include "tasks/flight_config.hpp"
#include "tasks/mission_kit.hpp"

namespace swiftlet::tasks::kits {

extern const MissionKit pampc_circle;
const MissionKit pampc_circle{
    .name = "pampc_circle",
    .section = "circle",
    .summary = "circle a point of interest with the perception-aware MPC (B.5.2)",
    .make_params = params_of<mission::PampcCircleParams>,
    .make = mission_from_params<mission::PampcCircleMission, mission::PampcCircleParams>,
};

}  // namespace swiftlet::tasks::kits
