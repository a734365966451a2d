// SPDX-License-Identifier: Apache-2.0
// Every mission file in config/ loads without errors with the vehicle it names, and what it
// loads is what the file says (a key silently ignored would show here).
#include <algorithm>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "core/param_loader.hpp"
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

// Thrust limits follow the vehicle: each mission's controllers may command a share of what its
// vehicle's rotors can do, never more, and swapping the vehicle moves the limit with it.
TEST(ConfigFiles, ThrustLimitsAreSharesOfTheVehiclesFullThrust) {
  for (const tasks::MissionKit* kit : tasks::mission_kits()) {
    SimConfig cfg;
    std::vector<std::string> errors;
    ASSERT_TRUE(load_sim_config(kConfigDir, kit->name, "", {}, cfg, errors)) << kit->name;
    const double full = cfg.flight.vehicle.max_collective_accel_mps2();
    const auto position = cfg.flight.position_controller_for_vehicle();
    const auto mpc = cfg.flight.mpc_for_vehicle();
    EXPECT_LE(position.c_max_mps2, full + 1e-12) << kit->name;
    EXPECT_LE(mpc.model.c_max_mps2, full + 1e-12) << kit->name;
    EXPECT_DOUBLE_EQ(position.c_max_mps2, cfg.flight.position_controller.c_max_frac * full) << kit->name;
    EXPECT_GT(position.c_max_mps2, position.c_min_mps2 + 5.0) << kit->name;
  }
  SimConfig pampc;
  std::vector<std::string> errors;
  ASSERT_TRUE(load_sim_config(kConfigDir, "pampc_circle", "", {}, pampc, errors));
  // pampc_420g: 4 x 2.06 N on 0.42 kg = 19.6 m/s² (T/W ~2, B.5.1); the MPC may use 87 % of it.
  EXPECT_NEAR(pampc.flight.mpc_for_vehicle().model.c_max_mps2, 0.87 * 4.0 * 2.06 / 0.42, 1e-9);
  SimConfig heavier;
  ASSERT_TRUE(load_sim_config(kConfigDir, "pampc_circle", "", {"vehicle.m_body_kg=0.376"}, heavier, errors));
  EXPECT_NEAR(heavier.flight.mpc_for_vehicle().model.c_max_mps2, 0.87 * 4.0 * 2.06 / 0.52, 1e-9);
}

// The IMU is the vehicle's sensor: every mission flown with a vehicle gets that vehicle's noise,
// and `--set vehicle.imu.KEY` changes it.
TEST(ConfigFiles, TheImuComesFromTheVehicleFile) {
  for (const tasks::MissionKit* kit : tasks::mission_kits()) {
    SimConfig cfg;
    std::vector<std::string> errors;
    ASSERT_TRUE(load_sim_config(kConfigDir, kit->name, "", {}, cfg, errors)) << kit->name;
    YAML::Node vehicle;
    std::string err;
    ASSERT_TRUE(load_yaml_file(kConfigDir + "/vehicles/" + cfg.flight.vehicle_file + ".yaml", vehicle, err)) << err;
    EXPECT_EQ(cfg.vehicle().imu.sigma_acc_noise, vehicle["imu"]["sigma_acc_noise"].as<double>()) << kit->name;
    EXPECT_EQ(cfg.vehicle().imu.sigma_gyro_noise, vehicle["imu"]["sigma_gyro_noise"].as<double>()) << kit->name;
  }
  SimConfig cfg;
  std::vector<std::string> errors;
  ASSERT_TRUE(load_sim_config(kConfigDir, "hover", "", {"vehicle.imu.sigma_acc_noise=0.05"}, cfg, errors));
  EXPECT_EQ(cfg.vehicle().imu.sigma_acc_noise, 0.05);
}

// The pose sensor is the vehicle's too: its rate, latency and noise come from the vehicle file
// (`--set vehicle.pose_sensor.KEY`); how it degrades in the world is the mission's `vio:`.
TEST(ConfigFiles, ThePoseSensorComesFromTheVehicleFile) {
  for (const tasks::MissionKit* kit : tasks::mission_kits()) {
    SimConfig cfg;
    std::vector<std::string> errors;
    ASSERT_TRUE(load_sim_config(kConfigDir, kit->name, "", {}, cfg, errors)) << kit->name;
    YAML::Node vehicle;
    std::string err;
    ASSERT_TRUE(load_yaml_file(kConfigDir + "/vehicles/" + cfg.flight.vehicle_file + ".yaml", vehicle, err)) << err;
    const YAML::Node file = vehicle["pose_sensor"];
    ASSERT_TRUE(file) << cfg.flight.vehicle_file;
    const msg::PoseSensorSpec& spec = cfg.vehicle().pose_sensor;
    EXPECT_EQ(spec.rate_hz, file["rate_hz"].as<double>()) << kit->name;
    EXPECT_EQ(spec.latency_s, file["latency_s"].as<double>()) << kit->name;
    EXPECT_EQ(spec.sigma_p_m, file["sigma_p_m"].as<double>()) << kit->name;
    EXPECT_EQ(spec.sigma_q_rad, file["sigma_q_rad"].as<double>()) << kit->name;
  }
  SimConfig cfg;
  std::vector<std::string> errors;
  ASSERT_TRUE(load_sim_config(kConfigDir, "hover", "", {"vehicle.pose_sensor.sigma_p_m=0.02", "vio.lost_after_s=3"},
                              cfg, errors));
  EXPECT_EQ(cfg.vehicle().pose_sensor.sigma_p_m, 0.02);
  EXPECT_EQ(cfg.vio.lost_after_s, 3.0);
}

TEST(ConfigFiles, EveryMissionFileIsAKnownMission) {
  for (const auto& entry : std::filesystem::directory_iterator(kConfigDir + "/missions")) {
    const std::string name = entry.path().stem().string();
    EXPECT_NE(tasks::find_mission_kit(name), nullptr) << entry.path();
  }
}

// config/validation/ holds `--config` files of known missions (App. C's pillar): each loads.
TEST(ConfigFiles, EveryValidationFileLoads) {
  for (const auto& entry : std::filesystem::directory_iterator(kConfigDir + "/validation")) {
    YAML::Node root;
    std::string err;
    ASSERT_TRUE(load_yaml_file(entry.path().string(), root, err)) << err;
    SimConfig cfg;
    std::vector<std::string> errors;
    EXPECT_TRUE(load_sim_config(kConfigDir, root["mission"].as<std::string>(), entry.path().string(), {}, cfg, errors))
        << entry.path() << ": " << (errors.empty() ? "" : errors.front());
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

// Strict configuration (a mistake is an error naming file, key and what was expected).
class StrictConfig : public ::testing::Test {
 protected:
  std::filesystem::path dir_ = std::filesystem::temp_directory_path() / ("swiftlet_strict_" + std::to_string(::getpid()));
  void SetUp() override { std::filesystem::create_directories(dir_); }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string write(const std::string& name, const std::string& text) {
    const auto p = dir_ / name;
    std::ofstream(p) << text;
    return p.string();
  }
  std::vector<std::string> errors_of(const std::string& mission, const std::string& file,
                                     const std::vector<std::string>& sets = {}) {
    SimConfig cfg;
    std::vector<std::string> errors;
    EXPECT_FALSE(load_sim_config(kConfigDir, mission, file, sets, cfg, errors));
    return errors;
  }
  static bool has(const std::vector<std::string>& errors, const std::string& what) {
    return std::any_of(errors.begin(), errors.end(), [&](const std::string& e) { return e.find(what) != std::string::npos; });
  }
};

TEST_F(StrictConfig, DuplicateKeyIsAnErrorWithBothLines) {
  const auto f = write("dup.yaml", "mission: hover\nvehicle_file: foldable_580g\nhover:\n  hover_time_s: 2\n  hover_time_s: 9\n");
  const auto e = errors_of("hover", f);
  EXPECT_TRUE(has(e, "line 5: key 'hover_time_s' appears twice in the same mapping (first on line 4)")) << e[0];
}

TEST_F(StrictConfig, AnotherMissionsKeyIsNamedAsSuch) {
  const auto e = errors_of("hover", "", {"gap.roll_deg=45"});
  ASSERT_EQ(e.size(), 1u);
  EXPECT_TRUE(has(e, "--set gap.roll_deg=45: key 'gap': mission 'hover' does not read it (gap, fold_gap, tour do)")) << e[0];
  EXPECT_TRUE(has(errors_of("gap", "", {"fault.detection_gap_s=2"}), "(landing, tour do)"));
}

// A vehicle's sensor section in a mission file (or a --set of it) says where the sensor is described.
TEST_F(StrictConfig, SensorSectionsInAMissionAreTheVehicles) {
  const auto f = write("pose.yaml", "mission: hover\nvehicle_file: foldable_580g\npose_sensor:\n  sigma_p_m: 0.1\n");
  auto e = errors_of("hover", f);
  ASSERT_EQ(e.size(), 1u);
  EXPECT_TRUE(has(e, f + ": key 'pose_sensor': the pose sensor is the vehicle's: its section is in "
                         "config/vehicles/foldable_580g.yaml (or --set vehicle.pose_sensor.KEY=VALUE)")) << e[0];
  e = errors_of("gap", "", {"pose_sensor.sigma_p_m=0.1", "imu.sigma_acc_noise=0.1"});
  ASSERT_EQ(e.size(), 2u);
  EXPECT_TRUE(has(e, "--set pose_sensor.sigma_p_m=0.1: key 'pose_sensor': the pose sensor is the vehicle's: its "
                     "section is in config/vehicles/gap_830g.yaml")) << e[0];
  EXPECT_TRUE(has(e, "--set imu.sigma_acc_noise=0.1: key 'imu': the IMU is the vehicle's")) << e[1];
}

TEST_F(StrictConfig, EmptyOrOtherMissionsFileIsRefused) {
  EXPECT_TRUE(has(errors_of("hover", write("empty.yaml", "")), "key 'mission': missing"));
  const auto copy = write("hover_copy.yaml", "mission: hover\nvehicle_file: foldable_580g\n");
  EXPECT_TRUE(has(errors_of("gap", copy), "key 'mission': this is a 'hover' configuration, not 'gap'"));
  EXPECT_TRUE(has(errors_of("hover", dir_.string()), "is a directory, expected a YAML file"));
}

TEST_F(StrictConfig, SetTrimsSpacesAroundKeyAndValue) {
  SimConfig cfg;
  std::vector<std::string> errors;
  ASSERT_TRUE(load_sim_config(kConfigDir, "hover", "", {"hover.hover_time_s = 2.5 "}, cfg, errors)) << errors[0];
  EXPECT_EQ(cfg.flight.mission_as<mission::HoverMissionParams>().hover_time_s, 2.5);
  EXPECT_TRUE(has(errors_of("hover", "", {"hover.hover time_s=2"}), "a key has no spaces"));
}

TEST_F(StrictConfig, RelativeTrackFileIsRelativeToTheConfigFile) {
  // A copy of the trajectory beside a copy of track.yaml: found there, not in config/missions/.
  std::filesystem::copy_file(std::string(SWIFTLET_DATA_DIR) + "/trajectory_uzhfpv/indoor_forward_5_snapdragon_with_gt.txt",
                             dir_ / "flight.txt");
  const auto f = write("my_track.yaml", "mission: track\nvehicle_file: pampc_420g\ncontroller: {type: pampc}\n"
                                        "track: {file: flight.txt, start_s: 1.0, track_s: 5.0}\n");
  SimConfig cfg;
  std::vector<std::string> errors;
  ASSERT_TRUE(load_sim_config(kConfigDir, "track", f, {}, cfg, errors)) << errors[0];
}

}  // namespace
}  // namespace swiftlet::sim
