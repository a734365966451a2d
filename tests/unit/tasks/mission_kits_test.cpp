// SPDX-License-Identifier: Apache-2.0
// The flight half of the mission kits: every registered kit builds its parameters and its state
// machine; the configuration carries exactly the chosen mission's section; the valid() hook
// reports cross-checks by key; a recorded configuration reads back without the world's sections.
#include <gtest/gtest.h>

#include "pipelines/mission/hover_mission.hpp"
#include "pipelines/mission/pampc_circle_mission.hpp"
#include "tasks/flight_config.hpp"
#include "tasks/mission_kit.hpp"

namespace swiftlet::tasks {
namespace {

TEST(MissionKits, EveryKitBuildsItsParamsAndStateMachine) {
  ASSERT_FALSE(mission_kits().empty());
  for (const MissionKit* kit : mission_kits()) {
    EXPECT_EQ(find_mission_kit(kit->name), kit);
    FlightConfig cfg = FlightConfig::for_mission(*kit);
    const nlohmann::json j = params_to_json(cfg);
    EXPECT_TRUE(j.contains(kit->section)) << kit->name;
    for (const MissionKit* other : mission_kits()) {
      if (std::string(other->section) != kit->section) {
        EXPECT_FALSE(j.contains(other->section)) << kit->name;
      }
    }
    if (kit->prepare == nullptr) {  // track needs its file first
      EXPECT_NE(kit->make(cfg), nullptr) << kit->name;
    }
  }
  EXPECT_EQ(find_mission_kit("nope"), nullptr);
}

TEST(MissionKits, ValidHookReportsCrossChecksByKey) {
  FlightConfig cfg = FlightConfig::for_mission(*find_mission_kit("pampc_circle"));
  std::vector<std::string> errors;
  const YAML::Node root = YAML::Load("circle: {radius_m: 0.5, ramp_s: 5}\nperception: {mode: camera}");
  read_params(root, ParamOrigins{"test.yaml", {}}, cfg, errors);
  ASSERT_EQ(errors.size(), 2u);
  EXPECT_NE(errors[0].find("test.yaml: key 'circle.ramp_s': the speed ramps"), std::string::npos) << errors[0];
  EXPECT_NE(errors[1].find("key 'perception.mode': 'camera' is the gap mission's"), std::string::npos) << errors[1];
  EXPECT_EQ(cfg.mission_as<mission::PampcCircleParams>().ramp_s, 5.0);
  EXPECT_THROW((void)cfg.mission_params.as<mission::HoverMissionParams>(), std::bad_cast);
}

TEST(MissionKits, RecordedConfigReadsBackWithoutTheWorld) {
  FlightConfig recorded = FlightConfig::for_mission(*find_mission_kit("hover"));
  recorded.ekf.gate_chi2 = 17.5;
  nlohmann::json j = flight_config_to_json(recorded);
  j["config"]["plant"] = {{"step_s", 0.001}};  // a world section, as `swiftlet sim --record` writes
  FlightConfig back;
  std::vector<std::string> errors;
  ASSERT_TRUE(flight_config_from_json(j, "log /config", {"hover.hover_time_s=2"}, back, errors))
      << (errors.empty() ? "" : errors[0]);
  EXPECT_EQ(back.mission, "hover");
  EXPECT_EQ(back.ekf.gate_chi2, 17.5);
  EXPECT_EQ(back.mission_as<mission::HoverMissionParams>().hover_time_s, 2.0);
  errors.clear();
  EXPECT_FALSE(flight_config_from_json(j, "log /config", {"plant.step_s=0.002"}, back, errors));
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_NE(errors[0].find("key 'plant'"), std::string::npos) << errors[0];
}

}  // namespace
}  // namespace swiftlet::tasks
