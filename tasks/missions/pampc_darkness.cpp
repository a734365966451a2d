// SPDX-License-Identifier: Apache-2.0
// Mission kit `pampc_darkness`: a rectangle without heading reference between two light spots (B.5.2)
#include "pipelines/mission/pampc_darkness_mission.hpp"
#include "tasks/flight_config.hpp"
#include "tasks/mission_kit.hpp"

namespace swiftlet::tasks::kits {

extern const MissionKit pampc_darkness;
const MissionKit pampc_darkness{
    .name = "pampc_darkness",
    .section = "darkness",
    .summary = "a rectangle without heading reference between two light spots (B.5.2)",
    .make_params = params_of<mission::PampcDarknessParams>,
    .make = mission_from_params<mission::PampcDarknessMission, mission::PampcDarknessParams>,
};

}  // namespace swiftlet::tasks::kits
