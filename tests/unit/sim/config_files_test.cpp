// SPDX-License-Identifier: Apache-2.0
// Every mission file in config/ loads without errors with the vehicle it names, and what it
// loads is what the file says (a key silently ignored would show here).
#include <algorithm>
#include <filesystem>

#include <gtest/gtest.h>

#include "pipelines/mission/hover_mission.hpp"
#include "sim/missions/sim_kit.hpp"
#include "sim/sim_config.hpp"
#include "tasks/mission_kit.hpp"

namespace swiftlet::sim {
namespace {

const std::string kConfigDir = std::string(SWIFTLET_SOURCE_DIR) + "/config";

TEST(ConfigFiles, EveryKnownMissionLoads) {
  for (const tasks::MissionKit* kit : tasks::mission_kits()) {
    const std::string mission = kit->name;
    SimConfig cfg;
    std::vector<std::string> errors;
    EXPECT_TRUE(load_sim_config(kConfigDir, mission, "", {}, cfg, errors)) << mission;
    for (const auto& e : errors) ADD_FAILURE() << e;
  }
}

TEST(ConfigFiles, EveryMissionFileIsAKnownMission) {
  for (const auto& entry : std::filesystem::directory_iterator(kConfigDir + "/missions")) {
    const std::string name = entry.path().stem().string();
    EXPECT_NE(tasks::find_mission_kit(name), nullptr) << entry.path();
  }
}

// Each flight kit has a simulated world and the other way round (the two registries agree).
TEST(ConfigFiles, EveryMissionKitHasASimKit) {
  for (const tasks::MissionKit* kit : tasks::mission_kits()) EXPECT_NE(find_sim_kit(kit->name), nullptr) << kit->name;
  for (const SimKit* kit : sim_kits()) EXPECT_NE(tasks::find_mission_kit(kit->name), nullptr) << kit->name;
}

TEST(ConfigFiles, FoldableVehicleMatchesThesis) {
  SimConfig cfg;
  std::vector<std::string> errors;
  ASSERT_TRUE(load_sim_config(kConfigDir, "hover", "", {}, cfg, errors));
  EXPECT_EQ(cfg.flight.vehicle.name, "foldable_580g");
  EXPECT_NEAR(cfg.flight.vehicle.total_mass_kg(), 0.580, 1e-9);  // E.4.1: 580 g take-off weight
  // 47 cm tip-to-tip diagonal in X (E.4.1): rotor axis at sqrt(2)·l + b from the centre.
  const double diagonal = 2.0 * (std::sqrt(2.0) * cfg.flight.vehicle.l_pivot_m + cfg.flight.vehicle.b_arm_m + cfg.flight.vehicle.r_rot_m);
  EXPECT_NEAR(diagonal, 0.47, 0.005);
}

TEST(ConfigFiles, OverridesApplyAndVehicleOverridesReachTheVehicle) {
  SimConfig cfg;
  std::vector<std::string> errors;
  ASSERT_TRUE(load_sim_config(kConfigDir, "hover", "", {"hover.hover_time_s=2.5", "vehicle.alpha_s=0.05"}, cfg,
                              errors));
  EXPECT_EQ(cfg.flight.mission_as<mission::HoverMissionParams>().hover_time_s, 2.5);
  EXPECT_EQ(cfg.flight.vehicle.alpha_s, 0.05);
}

TEST(ConfigFiles, ErrorsAreAllCollected) {
  SimConfig cfg;
  std::vector<std::string> errors;
  EXPECT_FALSE(load_sim_config(kConfigDir, "hover", "", {"hover.nope=1", "ekf.max_delay_s=abc", "vehicle.typo=3"},
                               cfg, errors));
  ASSERT_EQ(errors.size(), 3u);
  auto mentioned = [&](const std::string& what) {
    return std::any_of(errors.begin(), errors.end(), [&](const std::string& e) { return e.find(what) != std::string::npos; });
  };
  EXPECT_TRUE(mentioned("--set hover.nope=1: key 'hover.nope': unknown key"));
  EXPECT_TRUE(mentioned("--set ekf.max_delay_s=abc: key 'ekf.max_delay_s': expected a number"));
  EXPECT_TRUE(mentioned("--set vehicle.typo=3: key 'typo': unknown key"));
}

}  // namespace
}  // namespace swiftlet::sim
