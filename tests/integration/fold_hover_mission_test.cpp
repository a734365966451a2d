// SPDX-License-Identifier: Apache-2.0
// Lockstep `fold_hover` missions through the real binary (App. E, Table E.1): the vehicle folds in
// the air through X, T, H, O and a random morphology and holds each within the thesis' hover
// errors, with the rate loop re-solving its gains at every transition step and never overrunning.
// Baselines: a controller that keeps X's model (morphology_aware=false) loses the vehicle, and one
// that ignores the propellers' overlap losses sags in O. The `morphology` key sets where any
// mission starts.
#include <array>
#include <fstream>
#include <map>
#include <string>

#include <gtest/gtest.h>

#include "../support/run_swiftlet.hpp"
#include "read_summary.hpp"

namespace swiftlet::testing {
namespace {

// Table E.1: mean absolute hover error per axis, m.
const std::map<std::string, std::array<double, 3>> kTableE1{
    {"X", {0.022, 0.014, 0.024}}, {"T", {0.029, 0.026, 0.031}}, {"H", {0.035, 0.022, 0.029}}, {"O", {0.084, 0.127, 0.119}}};

nlohmann::json fly(const std::string& name, const std::string& sets, int expected_exit = 0) {
  const auto dir = fresh_dir(name);
  const RunResult r = run_swiftlet("sim fold_hover --set fold_hover.hold_s=10 " + sets + " --out " + dir.string());
  EXPECT_EQ(r.exit_code, expected_exit) << r.output;
  return read_summary(dir);
}

TEST(FoldHoverMission, HoldsEveryMorphologyWithinTableE1) {
  const nlohmann::json s = fly("fold", "--seed 1");
  ASSERT_TRUE(s["success"].get<bool>()) << s.dump(2);
  const auto& m = s["metrics"];
  EXPECT_EQ(m["morphologies"], nlohmann::json::array({"X", "T", "H", "O", "random"}));
  for (const auto& [name, table] : kTableE1) {
    for (int axis = 0; axis < 3; ++axis) {
      const double err = m["pos_err_mean_m"][name][axis];
      RecordProperty(name + "_axis" + std::to_string(axis), std::to_string(err));
      EXPECT_LT(err, table[static_cast<size_t>(axis)]) << name << " axis " << axis;
      EXPECT_GT(err, 0.0) << name;  // noisy pose: zero would mean nothing was scored
    }
    EXPECT_GT(m["hold_samples"][name].get<int>(), 7000) << name;  // 8 s of each 10 s hold
  }
  // The random morphology is asymmetric and still held (the thesis: "randomly generated").
  for (int axis = 0; axis < 3; ++axis) EXPECT_LT(m["pos_err_mean_m"]["random"][axis].get<double>(), 0.03);
  // Every transition ran in small steps, each re-solving the LQR (E.3.2), none refused, within
  // the rate loop's CPU budget (overruns count CPU time in lockstep; wall time under load is noise).
  EXPECT_GT(m["morph_steps"].get<int>(), 100);
  EXPECT_EQ(m["morph_rejected"].get<int>(), 0);
  EXPECT_LT(m["transition_max_err_m"].get<double>(), 0.2);
  EXPECT_EQ(s["tasks"]["rate_loop"]["overruns"].get<int>(), 0);
}

TEST(FoldHoverMission, ARigidFrameControllerLosesTheVehicle) {
  const nlohmann::json s = fly("rigid", "--seed 1 --set rate_controller.morphology_aware=false", 1);
  EXPECT_FALSE(s["success"].get<bool>());
  EXPECT_TRUE(s["metrics"]["crashed"].get<bool>());
}

TEST(FoldHoverMission, IgnoringOverlapLossesSagsInO) {
  const nlohmann::json aware = fly("overlap_on", "--seed 2 --set fold_hover.sequence=O");
  const nlohmann::json blind = fly("overlap_off", "--seed 2 --set fold_hover.sequence=O --set rate_controller.overlap_compensation=false");
  const double z_aware = aware["metrics"]["pos_err_mean_m"]["O"][2];
  const double z_blind = blind["metrics"]["pos_err_mean_m"]["O"][2];
  RecordProperty("O_z_err_compensated", std::to_string(z_aware));
  RecordProperty("O_z_err_uncompensated", std::to_string(z_blind));
  EXPECT_GT(z_blind, 5.0 * z_aware);
  EXPECT_GT(z_blind, kTableE1.at("O")[2]);
}

TEST(FoldHoverMission, SameSeedSameRandomMorphologyAndMetrics) {
  const std::string sets = "--set fold_hover.hold_s=3 --set fold_hover.sequence=random ";
  const nlohmann::json a = fly("det_a", sets + "--seed 5");
  const nlohmann::json b = fly("det_b", sets + "--seed 5");
  const nlohmann::json c = fly("det_c", sets + "--seed 6");
  EXPECT_EQ(a["metrics"].dump(), b["metrics"].dump());
  EXPECT_NE(a["metrics"]["theta_deg"]["random"], c["metrics"]["theta_deg"]["random"]);
}

// E.4.3's dynamic flight: X -> T -> H -> O while flying laps at 2 m/s, within 0.3 m of the circle.
TEST(FoldCircleMission, FoldsThroughEveryMorphologyWithoutLeavingTheCircle) {
  const auto dir = fresh_dir("fold_circle");
  const RunResult r = run_swiftlet("sim fold_circle --seed 1 --out " + dir.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto s = read_summary(dir);
  const auto& m = s["metrics"];
  EXPECT_TRUE(s["success"].get<bool>());
  EXPECT_EQ(m["transitions"].get<int>(), 4);
  EXPECT_LT(m["circle_dev_max_m"].get<double>(), 0.3);
  RecordProperty("circle_dev_max_m", std::to_string(m["circle_dev_max_m"].get<double>()));
  EXPECT_GT(m["morph_steps"].get<int>(), 100);
  EXPECT_EQ(s["tasks"]["rate_loop"]["overruns"].get<int>(), 0);
  // Baselines: the rigid-frame controller crashes; the overlap-blind one leaves the circle.
  for (const char* set : {"rate_controller.morphology_aware=false", "rate_controller.overlap_compensation=false"}) {
    const auto off = fresh_dir("fold_circle_off");
    EXPECT_EQ(run_swiftlet(std::string("sim fold_circle --seed 1 --set ") + set + " --out " + off.string()).exit_code, 1) << set;
    EXPECT_GT(read_summary(off)["metrics"]["circle_dev_max_m"].get<double>(), 0.3) << set;
  }
}

// E.4.4's gap squeeze with automatic selection: a window narrower than X passes in H (measured by
// the forward camera), a hole in a ceiling in O (configured) and one in a floor in O (measured by
// the down camera from above); forced to stay in X the vehicle hits every frame.
TEST(FoldGapMission, ChoosesTheMorphologyThatFitsAndPassesWhereXCollides) {
  const std::string ceiling = "--config " + std::string(SWIFTLET_SOURCE_DIR) + "/config/validation/fold_gap_ceiling.yaml ";
  const std::string floor = "--config " + std::string(SWIFTLET_SOURCE_DIR) + "/config/validation/fold_gap_floor.yaml ";
  for (const auto& [config, expected] :
       {std::pair{std::string(), "H"}, std::pair{ceiling, "O"}, std::pair{floor, "O"}}) {
    const auto dir = fresh_dir("fold_gap");
    const RunResult r = run_swiftlet("sim fold_gap --seed 3 " + config + "--out " + dir.string());
    ASSERT_EQ(r.exit_code, 0) << r.output;
    const auto m = read_summary(dir)["metrics"];
    EXPECT_EQ(m["morphology_chosen"], expected);
    EXPECT_TRUE(m["passed"].get<bool>());
    EXPECT_FALSE(m["collided"].get<bool>());
    EXPECT_GT(m["min_clearance_m"].get<double>(), 0.0);
    const auto forced = fresh_dir("fold_gap_x");
    EXPECT_EQ(run_swiftlet("sim fold_gap --seed 3 " + config + "--set fold_gap.force_morphology=X --out " + forced.string())
                  .exit_code,
              1);
    const auto mx = read_summary(forced)["metrics"];
    EXPECT_TRUE(mx["collided"].get<bool>()) << expected;
    EXPECT_LT(mx["min_clearance_m"].get<double>(), 0.0);
  }
}

// Camera mode: the forward camera measures the gap (position, orientation, size) and the
// mission plans through what it measured. Where the configuration misplaces and misjudges the
// gap (config/validation/fold_gap_prior.yaml: told 50 cm wide, X would fit; it is 30 cm, 18 cm
// off), the measured gap is flown in H; trusting the configuration (oracle) stays in X and hits.
TEST(FoldGapMission, FliesTheGapItMeasuresNotTheOneItIsTold) {
  const std::string prior = "--config " + std::string(SWIFTLET_SOURCE_DIR) + "/config/validation/fold_gap_prior.yaml ";
  const auto dir = fresh_dir("fold_gap_prior");
  const RunResult r = run_swiftlet("sim fold_gap --seed 4 " + prior + "--out " + dir.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto m = read_summary(dir)["metrics"];
  EXPECT_EQ(m["morphology_chosen"], "H");
  EXPECT_GT(m["gap_sightings"].get<int>(), 20);
  EXPECT_NEAR(m["measured_height_m"].get<double>(), 0.30, 0.01);
  EXPECT_NEAR(m["measured_width_m"].get<double>(), 0.80, 0.01);
  EXPECT_LT(m["measured_center_err_m"].get<double>(), 0.02);
  EXPECT_TRUE(m["passed"].get<bool>());
  EXPECT_FALSE(m["collided"].get<bool>());
  const auto oracle = fresh_dir("fold_gap_prior_oracle");
  EXPECT_EQ(run_swiftlet("sim fold_gap --seed 4 " + prior + "--set perception.mode=oracle --out " + oracle.string()).exit_code, 1);
  const auto mo = read_summary(oracle)["metrics"];
  EXPECT_EQ(mo["morphology_chosen"], "current");
  EXPECT_TRUE(mo["collided"].get<bool>());
}

TEST(Morphology, AnyMissionStartsInTheMorphologySet) {
  const auto dir = fresh_dir("hover_h");
  const RunResult r = run_swiftlet("sim hover --seed 1 --set hover.hover_time_s=3 --set morphology=H --out " + dir.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto s = read_summary(dir);
  EXPECT_LT(s["metrics"]["pos_err_rms_m"].get<double>(), 0.05);
  // The recorded parameters show the angles flown.
  std::ifstream in(dir / "params.txt");
  bool found = false;
  for (std::string line; std::getline(in, line);) found |= line == "morphology = H";
  EXPECT_TRUE(found);
}

TEST(Morphology, BadValuesAreRefusedWithExit2) {
  for (const char* bad : {"Y", "10,20,30", "10,20,30,200", "a,b,c,d"}) {
    const auto dir = fresh_dir("bad_morph");
    const RunResult r = run_swiftlet(std::string("sim hover --set morphology=") + bad + " --out " + dir.string());
    EXPECT_EQ(r.exit_code, 2) << bad << ": " << r.output;
    EXPECT_NE(r.output.find("morphology"), std::string::npos) << r.output;
  }
  const auto dir = fresh_dir("bad_seq");
  const RunResult r = run_swiftlet("sim fold_hover --set fold_hover.sequence=X,Q --out " + dir.string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("fold_hover.sequence"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace swiftlet::testing
