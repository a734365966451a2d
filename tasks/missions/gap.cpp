// SPDX-License-Identifier: Apache-2.0
// Mission kit `gap`: plan and fly the traverse of a narrow inclined gap (App. A); in camera mode
// the forward fisheye's gap detections feed the EKF.
#include "pipelines/mission/gap_mission.hpp"
#include "tasks/flight_config.hpp"
#include "tasks/mission_kit.hpp"

namespace swiftlet::tasks::kits {

constexpr const char* kSections[] = {"gap", "gap_detector", "gap_pose"};

extern const MissionKit gap;
const MissionKit gap{
    .name = "gap",
    .section = "gap_mission",
    .summary = "traverse a narrow inclined gap and recover (App. A)",
    .make_params = params_of<mission::GapMissionParams>,
    .make = [](const FlightConfig& cfg) -> std::unique_ptr<mission::Mission> {
      return std::make_unique<mission::GapMission>(cfg.mission_as<mission::GapMissionParams>(), cfg.gap);
    },
    .needs = [](const FlightConfig& cfg) {
      return MissionNeeds{.gap_detector = cfg.perception.mode == PerceptionParams::Mode::Camera};
    },
    .camera_perception = true,
    .sections = kSections,
};

}  // namespace swiftlet::tasks::kits
