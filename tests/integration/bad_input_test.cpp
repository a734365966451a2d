// SPDX-License-Identifier: Apache-2.0
// Bad input gets one clear error naming the problem and exit code 2 — never a crash or a default.
#include <filesystem>
#include <fstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "../support/run_swiftlet.hpp"

namespace swiftlet::testing {
namespace {

using ::testing::HasSubstr;

void expect_bad_input(const std::string& args, const std::string& must_mention) {
  const auto dir = fresh_dir("bad");
  const RunResult r = run_swiftlet(args + " --out " + dir.string());
  EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.output;
  EXPECT_THAT(r.output, HasSubstr(must_mention)) << args;
  EXPECT_THAT(r.output, HasSubstr("error")) << args;
  EXPECT_FALSE(std::filesystem::exists(dir / "summary.json")) << args;
}

std::filesystem::path write_file(const std::string& name, const std::string& text) {
  const auto path = fresh_dir("cfg") / name;
  std::ofstream(path) << text;
  return path;
}

TEST(BadInput, UnknownMission) { expect_bad_input("sim hovr", "unknown mission 'hovr'"); }

TEST(BadInput, UnknownSubcommandAndOption) {
  EXPECT_EQ(run_swiftlet("fly").exit_code, 2);
  EXPECT_EQ(run_swiftlet("sim hover --sed 3").exit_code, 2);
  EXPECT_EQ(run_swiftlet("sim hover --seed notanumber").exit_code, 2);
}

TEST(BadInput, UnknownSetKey) { expect_bad_input("sim hover --set ekf.sigma_acc=1", "ekf.sigma_acc"); }

TEST(BadInput, UnknownSetKeyMentionsOrigin) {
  expect_bad_input("sim hover --set hover.hieght=2", "--set hover.hieght=2");
}

TEST(BadInput, WrongTypeInSet) { expect_bad_input("sim hover --set hover.hover_time_s=long", "hover.hover_time_s"); }

TEST(BadInput, OutOfRange) { expect_bad_input("sim hover --set hover.takeoff_height_m=-3", "takeoff_height_m"); }

TEST(BadInput, VehicleKey) { expect_bad_input("sim hover --set vehicle.f_max_N=0.5", "f_max_N"); }

TEST(BadInput, MalformedSet) { expect_bad_input("sim hover --set justakey", "key=value"); }

TEST(BadInput, MissingConfigFile) {
  expect_bad_input("sim hover --config /nonexistent/hover.yaml", "/nonexistent/hover.yaml");
}

TEST(BadInput, UnknownKeyInYamlNamesFileAndKey) {
  const auto path = write_file("typo.yaml", "vehicle_file: foldable_580g\nhover:\n  hover_tme_s: 3\n");
  expect_bad_input("sim hover --config " + path.string(), path.string() + ": key 'hover.hover_tme_s': unknown key");
}

TEST(BadInput, WrongTypeInYaml) {
  const auto path = write_file("type.yaml", "mission: hover\nvehicle_file: foldable_580g\nvio:\n  lost_after_s: [1, 2]\n");
  expect_bad_input("sim hover --config " + path.string(), "vio.lost_after_s");
}

// Sensors are the vehicle's: an IMU section in a mission file says where it belongs.
TEST(BadInput, ImuSectionInAMissionFileNamesTheVehicleFile) {
  const auto path = write_file("imu.yaml", "mission: hover\nvehicle_file: foldable_580g\nimu:\n  sigma_acc_noise: 0.1\n");
  expect_bad_input("sim hover --config " + path.string(), "config/vehicles/foldable_580g.yaml");
}

TEST(BadInput, PoseSensorSectionInAMissionFileNamesTheVehicleFile) {
  const auto path = write_file("pose.yaml", "mission: hover\nvehicle_file: foldable_580g\npose_sensor:\n  sigma_p_m: 0.1\n");
  expect_bad_input("sim hover --config " + path.string(), "config/vehicles/foldable_580g.yaml");
  // A --set that addresses the mission's section instead of the vehicle's says so too.
  expect_bad_input("sim hover --set pose_sensor.sigma_p_m=0.1", "--set vehicle.pose_sensor.KEY=VALUE");
}

TEST(BadInput, SyntaxErrorInYamlNamesLine) {
  const auto path = write_file("syntax.yaml", "vehicle_file: foldable_580g\nhover: [unclosed\n");
  expect_bad_input("sim hover --config " + path.string(), "line");
}

TEST(BadInput, MissingVehicleFile) {
  const auto path = write_file("veh.yaml", "vehicle_file: no_such_vehicle\n");
  expect_bad_input("sim hover --config " + path.string(), "no_such_vehicle");
}

}  // namespace
}  // namespace swiftlet::testing
