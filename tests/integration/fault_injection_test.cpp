// SPDX-License-Identifier: Apache-2.0
// Injected faults (`fault.*`, sim/faults.hpp) in lockstep missions through the real binary, each
// against its baseline with the failsafe that handles it switched off (issue 12):
//   a VIO relocalization jump and IMU spikes / a bias jump: the EKF re-initializes from the pose
//   source after a rejection run (estimator_health.reinit) — without it the estimate is lost
//   (failsafe landing) or the vehicle comes down hard or crashes;
//   a permanent VIO loss: the Failsafe overlay lands blind near where it was — without it the
//   dead-reckoned vehicle drifts away or never lands;
//   a short VIO dropout, a short IMU dropout, a weak motor, thrust saturation: flown through;
//   a non-finite MPC command: the MPC task flies its position-controller fallback (counted);
//   a slow MPC: a deadline storm in the executive, and the failsafe hovers and lands — in lockstep
//   a slow step costs no sim time, so there the baseline only shows the storm go unanswered;
//   camera frames dropped or blacked out (gap, landing), an event storm (dodge): flown through,
//   counted;
//   in the real-time runtime, release jitter is flown through; a starved task (missed releases)
//   is a deadline storm the failsafe answers by landing — the baseline flies on.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "../support/run_swiftlet.hpp"
#include "read_summary.hpp"

namespace swiftlet::testing {
namespace {

const std::string kPoseJump =
    " --set fault.pose_jump.at_s=9 --set fault.pose_jump.for_s=100 --set fault.pose_jump.d_m=[1.5,0,0]";
const std::string kPoseLoss = " --set fault.pose_dropout.at_s=9 --set fault.pose_dropout.for_s=100";
const std::string kImuSpikes = " --set fault.imu_spike.at_s=8 --set fault.imu_spike.for_s=6";
const std::string kBiasJump =
    " --set fault.imu_bias_jump.at_s=8 --set fault.imu_bias_jump.for_s=100 --set fault.imu_bias_jump.acc_mps2=2"
    " --set fault.imu_bias_jump.gyro_radps=0.3";
const std::string kNoReinit = " --set estimator_health.reinit=false";
const std::string kNoFailsafe = " --set failsafe.enabled=false";

struct Flight {
  int exit_code = -1;
  nlohmann::json s;
  double ground_speed() const { return s["truth"]["max_ground_speed_mps"].get<double>(); }
  double horizontal_from_start() const {
    const auto& p = s["truth"]["final_p_W"];
    return std::hypot(p[0].get<double>(), p[1].get<double>());
  }
  bool crashed() const { return s["metrics"]["crashed"].get<bool>(); }
  // On the ground at the end, upright, and it came down no faster than a firm landing.
  bool landed_softly() const {
    return !crashed() && s["truth"]["final_p_W"][2].get<double>() < 0.1 &&
           s["truth"]["final_speed_mps"].get<double>() < 0.05 && ground_speed() < 0.8;
  }
};

Flight fly(const std::string& name, const std::string& args) {
  const auto dir = fresh_dir(name);
  const RunResult r = run_swiftlet(args + " --out " + dir.string());
  Flight run{r.exit_code, nlohmann::json()};
  if (r.exit_code == 0 || r.exit_code == 1) run.s = read_summary(dir);
  EXPECT_TRUE(r.exit_code == 0 || r.exit_code == 1) << r.output;
  return run;
}

TEST(FaultInjection, AVioJumpIsAbsorbedByReinitializingTheEkf) {
  const Flight with = fly("fault_jump", "sim hover --seed 1" + kPoseJump);
  ASSERT_EQ(with.exit_code, 0);
  EXPECT_TRUE(with.s["success"].get<bool>());
  EXPECT_EQ(with.s["faults"]["poses_jumped"].get<int>() > 100, true);
  EXPECT_GE(with.s["estimator"]["reinitializations"].get<int>(), 1);
  EXPECT_EQ(with.s["failsafe"]["engagements"].get<int>(), 0);
  EXPECT_TRUE(with.landed_softly());
  // The vehicle now flies in the jumped frame: it ends 1.5 m off, where its VIO says the start is.
  EXPECT_NEAR(with.s["truth"]["final_p_W"][0].get<double>(), -1.5, 0.2);

  // Baseline, neither re-initialization nor failsafe: the EKF refuses every pose until its
  // dead-reckoned covariance has grown enough to swallow the jump, and the vehicle comes down
  // on a wrong height, hard.
  const Flight without = fly("fault_jump_baseline", "sim hover --seed 1" + kPoseJump + kNoReinit + kNoFailsafe);
  EXPECT_EQ(without.s["estimator"]["reinitializations"].get<int>(), 0);
  EXPECT_GT(without.s["estimator"]["rejection_runs"].get<int>(), 10);
  EXPECT_FALSE(without.landed_softly());
  EXPECT_GT(without.ground_speed(), 2.0 * with.ground_speed());
}

TEST(FaultInjection, APermanentVioLossLandsBlindNearby) {
  const Flight with = fly("fault_vio_loss", "sim hover --seed 1" + kPoseLoss);
  EXPECT_EQ(with.exit_code, 1);  // the mission did not finish its hover: failed, safely
  EXPECT_FALSE(with.s["success"].get<bool>());
  EXPECT_NE(with.s["failure_reason"].get<std::string>().find("failsafe (estimate_lost)"), std::string::npos);
  EXPECT_EQ(with.s["failsafe"]["engagements"].get<int>(), 1);
  EXPECT_EQ(with.s["failsafe"]["phase"], "landed");
  EXPECT_EQ(with.s["estimator"]["health"], "Lost");
  // Lost 1.3 s after the loss (0.3 s to dead reckoning, 1 s of it).
  EXPECT_NEAR(with.s["failsafe"]["engaged_at_s"].get<double>(), 10.3, 0.05);
  EXPECT_TRUE(with.landed_softly());
  EXPECT_LT(with.horizontal_from_start(), 1.5);

  // Baseline without the failsafe: the mission flies on its dead-reckoned estimate, which drifts
  // (metres in ten seconds); it ends far away, hard, or not at all.
  const Flight without = fly("fault_vio_loss_baseline", "sim hover --seed 1" + kPoseLoss + kNoFailsafe);
  EXPECT_EQ(without.s["failsafe"]["engagements"].get<int>(), 0);
  EXPECT_TRUE(!without.landed_softly() || without.horizontal_from_start() > 5.0) << without.s["truth"].dump();
}

TEST(FaultInjection, AShortVioDropoutIsFlownThroughOnTheImu) {
  const Flight r = fly("fault_vio_short", "sim hover --seed 1 --set fault.pose_dropout.at_s=9 --set fault.pose_dropout.for_s=0.8");
  ASSERT_EQ(r.exit_code, 0);
  EXPECT_EQ(r.s["estimator"]["dead_reckoning_entries"].get<int>(), 1);
  EXPECT_EQ(r.s["estimator"]["lost_entries"].get<int>(), 0);
  EXPECT_EQ(r.s["failsafe"]["engagements"].get<int>(), 0);
  EXPECT_LT(r.s["metrics"]["pos_err_max_m"].get<double>(), 0.2);
}

TEST(FaultInjection, ImuSpikesAreSurvivedByReinitialization) {
  const Flight with = fly("fault_spikes", "sim hover --seed 1" + kImuSpikes);
  ASSERT_EQ(with.exit_code, 0);
  EXPECT_GT(with.s["faults"]["imu_spikes"].get<int>(), 50);
  EXPECT_EQ(with.s["failsafe"]["engagements"].get<int>(), 0);
  EXPECT_LT(with.s["metrics"]["pos_err_max_m"].get<double>(), 0.3);
  // Baseline: spikes knock the EKF off its poses for good; the estimate is lost and the failsafe lands.
  const Flight without = fly("fault_spikes_baseline", "sim hover --seed 1" + kImuSpikes + kNoReinit);
  EXPECT_EQ(without.exit_code, 1);
  EXPECT_EQ(without.s["failsafe"]["cause"], "estimate_lost");
}

TEST(FaultInjection, AnImuBiasJumpIsSurvivedByReinitialization) {
  const Flight with = fly("fault_bias", "sim hover --seed 1" + kBiasJump);
  ASSERT_EQ(with.exit_code, 0);
  EXPECT_LT(with.s["metrics"]["pos_err_max_m"].get<double>(), 0.5);
  EXPECT_TRUE(with.landed_softly());
  // Baseline: the EKF refuses the poses that disagree with its biased state; lost, and the blind
  // descent on that biased state is no better.
  const Flight without = fly("fault_bias_baseline", "sim hover --seed 1" + kBiasJump + kNoReinit);
  EXPECT_EQ(without.exit_code, 1);
  EXPECT_FALSE(without.landed_softly());
}

TEST(FaultInjection, ImuDropoutWeakMotorAndSaturationAreFlownThrough) {
  for (const auto& [name, args] :
       {std::pair<std::string, std::string>{"fault_imu_drop", " --set fault.imu_dropout.at_s=8 --set fault.imu_dropout.for_s=0.3"},
        {"fault_weak_motor", " --set fault.motor_weak.at_s=8 --set fault.motor_weak.for_s=100 --set fault.motor_weak.scale=0.7"},
        {"fault_saturation",
         " --set fault.motor_saturation.at_s=8 --set fault.motor_saturation.for_s=3 --set fault.motor_saturation.max_frac=0.4"}}) {
    const Flight r = fly(name, "sim hover --seed 1" + args);
    ASSERT_EQ(r.exit_code, 0) << name;
    EXPECT_TRUE(r.s["success"].get<bool>()) << name;
    EXPECT_TRUE(r.landed_softly()) << name << " " << r.s["truth"].dump();
    EXPECT_LT(r.s["metrics"]["pos_err_max_m"].get<double>(), 0.6) << name;
  }
}

TEST(FaultInjection, EveryMissionHasTheFailsafe) {
  // The overlay wraps every kit's mission: the same VIO loss ends a fold_hover and an MPC flight.
  for (const char* mission : {"fold_hover", "pampc_hover_to_hover"}) {
    const Flight r = fly(std::string("fault_all_") + mission,
                      std::string("sim ") + mission + " --seed 1 --set fault.pose_dropout.at_s=6 --set fault.pose_dropout.for_s=100");
    EXPECT_EQ(r.exit_code, 1) << mission;
    EXPECT_EQ(r.s["failsafe"]["cause"], "estimate_lost") << mission;
    EXPECT_EQ(r.s["failsafe"]["phase"], "landed") << mission;
    EXPECT_TRUE(r.landed_softly()) << mission << " " << r.s["truth"].dump();
  }
}

TEST(FaultInjection, ANonFiniteMpcCommandIsNeverFlown) {
  const Flight r = fly("fault_mpc_nan", "sim pampc_hover_to_hover --seed 1 --set fault.mpc_nan.at_s=6 --set fault.mpc_nan.for_s=0.5");
  ASSERT_EQ(r.exit_code, 0);
  EXPECT_EQ(r.s["mpc"]["non_finite"].get<int>(), 50);  // 0.5 s at 100 Hz
  EXPECT_EQ(r.s["mpc"]["fallback_entries"].get<int>(), 1);
  EXPECT_GE(r.s["mpc"]["fallback_ticks"].get<int>(), 50);
  EXPECT_TRUE(r.s["success"].get<bool>());
}

TEST(FaultInjection, ASlowMpcIsADeadlineStormThatTheFailsafeAnswers) {
  const std::string slow = " --set fault.mpc_slow.at_s=6 --set fault.mpc_slow.for_s=0.2 --set fault.mpc_slow.extra_ms=15";
  const Flight with = fly("fault_mpc_slow", "sim pampc_hover_to_hover --seed 1" + slow);
  EXPECT_EQ(with.exit_code, 1);
  EXPECT_GE(with.s["tasks"]["mpc"]["deadline_storms"].get<int>(), 1);
  EXPECT_EQ(with.s["failsafe"]["cause"], "deadline_storm");
  EXPECT_EQ(with.s["failsafe"]["phase"], "landed");
  EXPECT_TRUE(with.landed_softly()) << with.s["truth"].dump();
  const Flight without = fly("fault_mpc_slow_baseline", "sim pampc_hover_to_hover --seed 1" + slow + kNoFailsafe);
  EXPECT_GE(without.s["tasks"]["mpc"]["deadline_storms"].get<int>(), 1);
  EXPECT_EQ(without.s["failsafe"]["engagements"].get<int>(), 0);
}

TEST(FaultInjection, LostAndBlackedOutCameraFramesAreFlownThrough) {
  const Flight gap = fly("fault_gap_blackout",
                         "sim gap --seed 1 --set fault.camera_blackout.at_s=3 --set fault.camera_blackout.for_s=1");
  ASSERT_EQ(gap.exit_code, 0);
  EXPECT_GE(gap.s["faults"]["frames_blacked_out"].get<int>(), 29);  // 1 s at 30 Hz
  EXPECT_TRUE(gap.s["metrics"]["passed"].get<bool>());
  const std::string drops = " --set fault.camera_drop.at_s=0 --set fault.camera_drop.for_s=100 --set fault.camera_drop.frac=0.5";
  const Flight landing = fly("fault_landing_drops", "sim landing --seed 1" + drops +
                             " --set fault.camera_blackout.at_s=8 --set fault.camera_blackout.for_s=2");
  ASSERT_EQ(landing.exit_code, 0);
  EXPECT_GT(landing.s["faults"]["frames_dropped"].get<int>(), 50);
  EXPECT_GT(landing.s["faults"]["frames_blacked_out"].get<int>(), 10);
  EXPECT_TRUE(landing.s["metrics"]["landed"].get<bool>());
  EXPECT_LT(landing.s["metrics"]["touchdown_err_m"].get<double>(), 0.2);
  // The frames the camera lost are frames the detector never saw.
  const Flight clean = fly("fault_landing_clean", "sim landing --seed 1");
  EXPECT_LT(landing.s["tag_detector"]["frames"].get<int>(), clean.s["tag_detector"]["frames"].get<int>());
}

TEST(FaultInjection, AnEventStormIsFlownThroughAndCounted) {
  const Flight storm = fly("fault_storm", "sim dodge --seed 1 --set fault.event_storm.at_s=2 --set fault.event_storm.for_s=3");
  ASSERT_EQ(storm.exit_code, 0);
  EXPECT_GT(storm.s["faults"]["storm_events"].get<uint64_t>(), 1'000'000u);
  EXPECT_EQ(storm.s["metrics"]["hits"].get<int>(), 0);
  const Flight calm = fly("fault_storm_calm", "sim dodge --seed 1");
  // Ten times the events went into the detector.
  EXPECT_GT(storm.s["event_detector"]["events"].get<double>(), 2.0 * calm.s["event_detector"]["events"].get<double>());
}

TEST(FaultInjection, SchedulingFaultsNeedTheRealtimeRuntime) {
  const RunResult r = run_swiftlet("sim hover --set fault.clock_jitter.for_s=1 --out " + fresh_dir("fault_jitter_ls").string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("--realtime"), std::string::npos) << r.output;
  const RunResult bad = run_swiftlet("sim hover --realtime --set duration_s=1 --set fault.missed_releases.for_s=1 "
                                     "--set fault.missed_releases.task=nope --out " + fresh_dir("fault_miss_bad").string());
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.output.find("'nope' is not a periodic task"), std::string::npos) << bad.output;
}

TEST(FaultInjection, ReleaseJitterIsFlownThroughAndAStarvedTaskIsADeadlineStorm) {
  const Flight jitter = fly("fault_jitter", "sim hover --realtime --seed 1 --set fault.clock_jitter.at_s=3 "
                                            "--set fault.clock_jitter.for_s=8 --set fault.clock_jitter.max_us=800");
  ASSERT_EQ(jitter.exit_code, 0);
  EXPECT_TRUE(jitter.landed_softly());
  EXPECT_GT(jitter.s["tasks"]["rate_loop"]["lateness_us"]["max"].get<double>(), 400.0);  // the jitter is there
  const std::string starve = " --set fault.missed_releases.at_s=6 --set fault.missed_releases.for_s=0.5"
                             " --set fault.missed_releases.task=controller";
  const Flight with = fly("fault_starved", "sim hover --realtime --seed 1" + starve);
  EXPECT_GE(with.s["tasks"]["controller"]["missed"].get<int>(), 50);  // 0.5 s at 100 Hz
  EXPECT_GE(with.s["tasks"]["controller"]["deadline_storms"].get<int>(), 1);
  EXPECT_EQ(with.s["failsafe"]["cause"], "deadline_storm");
  EXPECT_EQ(with.s["failsafe"]["phase"], "landed");
  EXPECT_TRUE(with.landed_softly()) << with.s["truth"].dump();
  // Baseline: without the failsafe the storm goes unanswered and the mission flies on.
  const Flight without = fly("fault_starved_baseline", "sim hover --realtime --seed 1" + starve + kNoFailsafe);
  EXPECT_GE(without.s["tasks"]["controller"]["deadline_storms"].get<int>(), 1);
  EXPECT_EQ(without.s["failsafe"]["engagements"].get<int>(), 0);
}

TEST(FaultInjection, SameSeedAndFaultsGiveIdenticalRuns) {
  const Flight a = fly("fault_det_a", "sim hover --seed 4" + kImuSpikes + kPoseJump);
  const Flight b = fly("fault_det_b", "sim hover --seed 4" + kImuSpikes + kPoseJump);
  EXPECT_EQ(a.s["metrics"].dump(), b.s["metrics"].dump());
  EXPECT_EQ(a.s["truth"].dump(), b.s["truth"].dump());
  EXPECT_EQ(a.s["faults"].dump(), b.s["faults"].dump());
}

}  // namespace
}  // namespace swiftlet::testing
