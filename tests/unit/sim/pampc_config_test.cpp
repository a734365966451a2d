// SPDX-License-Identifier: Apache-2.0
// The PAMPC missions' configuration: the pampc_420g vehicle matches B.5.1, every pampc mission
// flies it with the MPC, and the cross-checks of the mission sections name the key.
#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

#include "core/msg/gravity.hpp"
#include "pipelines/mission/pampc_circle_mission.hpp"
#include "pipelines/mission/pampc_darkness_mission.hpp"
#include "sim/sim_config.hpp"
#include "tasks/mission_kit.hpp"

namespace swiftlet::sim {
namespace {

const std::string kConfigDir = std::string(SWIFTLET_SOURCE_DIR) + "/config";

TEST(PampcConfig, VehicleMatchesThesis) {
  SimConfig cfg;
  std::vector<std::string> errors;
  ASSERT_TRUE(load_sim_config(kConfigDir, "pampc_circle", "", {}, cfg, errors));
  const auto& v = cfg.flight.vehicle;
  EXPECT_EQ(v.name, "pampc_420g");
  EXPECT_NEAR(v.total_mass_kg(), 0.420, 1e-9);  // B.5.1: 420 g take-off weight
  // 220 mm motor to motor across the diagonal: rotor axes at √2·l + b from the centre (X).
  EXPECT_NEAR(2.0 * (std::sqrt(2.0) * v.l_pivot_m + v.b_arm_m), 0.220, 1e-4);
  for (double th : v.theta_rad) EXPECT_NEAR(th, M_PI / 4, 1e-12);
  EXPECT_NEAR(4.0 * v.f_max_N / (v.total_mass_kg() * kGravity_mps2), 2.0, 0.05);  // thrust-to-weight ~2
  EXPECT_LE(v.r_rot_m, 0.0635 + 1e-12);                                   // 5" props or smaller
  // Props clear each other: adjacent rotor axes are 220 mm / √2 apart.
  EXPECT_GT(0.220 / std::sqrt(2.0), 2.0 * v.r_rot_m);
  EXPECT_EQ(v.camera.tilt_down_deg, 45.0);  // B.5.1: forward-looking, tilted down 45°
  EXPECT_EQ(v.camera.width_px, 752);
  EXPECT_EQ(v.camera.height_px, 480);
}

TEST(PampcConfig, EveryPampcMissionFliesTheMpcOnPampc420g) {
  for (const tasks::MissionKit* kit : tasks::mission_kits()) {
    const std::string mission = kit->name;
    if (mission.rfind("pampc_", 0) != 0) continue;
    SimConfig cfg;
    std::vector<std::string> errors;
    ASSERT_TRUE(load_sim_config(kConfigDir, mission, "", {}, cfg, errors)) << mission;
    EXPECT_EQ(cfg.flight.vehicle_file, "pampc_420g") << mission;
    EXPECT_EQ(cfg.flight.controller.type, tasks::ControllerChoice::Type::Pampc) << mission;
    // The MPC's 2 s horizon (plus a mission period) fits into every published segment.
    if (mission == "pampc_circle") {
      EXPECT_GE(cfg.flight.mission_as<mission::PampcCircleParams>().window_s, 2.05);
    }
    if (mission == "pampc_darkness") {
      EXPECT_GE(cfg.flight.mission_as<mission::PampcDarknessParams>().window_s, 2.05);
    }
  }
}

TEST(PampcConfig, CircleSpeedRangeAndCrossChecksNameTheKey) {
  SimConfig cfg;
  std::vector<std::string> errors;
  EXPECT_TRUE(load_sim_config(kConfigDir, "pampc_circle", "", {"circle.speed_mps=1"}, cfg, errors));
  EXPECT_EQ(cfg.flight.mission_as<mission::PampcCircleParams>().speed_mps, 1.0);
  errors.clear();
  EXPECT_FALSE(load_sim_config(kConfigDir, "pampc_circle", "", {"circle.speed_mps=3.5"}, cfg, errors));
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_NE(errors[0].find("circle.speed_mps"), std::string::npos) << errors[0];
  errors.clear();
  EXPECT_FALSE(load_sim_config(kConfigDir, "pampc_circle", "", {"circle.radius_m=0.5", "circle.ramp_s=5"}, cfg,
                               errors));
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_NE(errors[0].find("circle.ramp_s"), std::string::npos) << errors[0];
  errors.clear();
  EXPECT_FALSE(load_sim_config(kConfigDir, "pampc_darkness", "", {"darkness.corner_m=2"}, cfg, errors));
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_NE(errors[0].find("darkness.corner_m"), std::string::npos) << errors[0];
}

}  // namespace
}  // namespace swiftlet::sim
