// SPDX-License-Identifier: Apache-2.0
// The TUM trajectory reader on the real UZH-FPV ground truth (tests/data/trajectory_uzhfpv)
// and on broken files, and the `track` mission's fitted preview segments against that real
// trajectory: what the MPC is asked to follow is the recorded flight to within millimetres.
#include "tasks/trajectory_file.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "core/msg/reference_sampling.hpp"
#include "core/msg/time.hpp"
#include "pipelines/mission/track_mission.hpp"

namespace swiftlet::tasks {
namespace {

const std::string kFpv = std::string(SWIFTLET_DATA_DIR) + "/trajectory_uzhfpv/indoor_forward_5_snapdragon_with_gt.txt";

std::string write_temp(const std::string& name, const std::string& text) {
  const auto path = std::filesystem::temp_directory_path() / ("swiftlet_traj_" + name);
  std::ofstream(path) << text;
  return path.string();
}

TEST(TumTrajectory, ReadsTheRealFpvFlight) {
  mission::SampledTrajectory traj;
  std::string err;
  ASSERT_TRUE(load_tum_trajectory(kFpv, traj, err)) << err;
  EXPECT_EQ(traj.t_s.size(), 9650u);  // data README: 500 Hz, 19.3 s
  EXPECT_NEAR(traj.t_end() - traj.t_begin(), 19.3, 0.01);
  EXPECT_NEAR(traj.p_W.front().x(), 7.481608, 1e-9);
  // Unwrapped heading: no ±2π jumps between 2 ms samples.
  for (size_t i = 1; i < traj.yaw_rad.size(); ++i) EXPECT_LT(std::abs(traj.yaw_rad[i] - traj.yaw_rad[i - 1]), 0.2);
}

TEST(TumTrajectory, RejectsBrokenFilesWithTheLine) {
  mission::SampledTrajectory traj;
  std::string err;
  EXPECT_FALSE(load_tum_trajectory("/nonexistent/traj.txt", traj, err));
  EXPECT_NE(err.find("cannot open"), std::string::npos);
  const std::string ok = "0.0 0 0 0 0 0 0 1\n";
  EXPECT_FALSE(load_tum_trajectory(write_temp("short", "# header\n" + ok + "0.1 0 0 x 0 0 0 1\n"), traj, err));
  EXPECT_NE(err.find(":3:"), std::string::npos) << err;
  EXPECT_FALSE(load_tum_trajectory(write_temp("time", ok + "0.0 1 0 0 0 0 0 1\n"), traj, err));
  EXPECT_NE(err.find("time does not increase"), std::string::npos) << err;
  EXPECT_FALSE(load_tum_trajectory(write_temp("quat", ok + "0.1 0 0 0 0 0 0 2\n"), traj, err));
  EXPECT_NE(err.find("not unit"), std::string::npos) << err;
  EXPECT_FALSE(load_tum_trajectory(write_temp("one", ok), traj, err));
  EXPECT_FALSE(load_tum_trajectory(write_temp("nan", ok + "0.1 nan 0 0 0 0 0 1\n"), traj, err));
  EXPECT_TRUE(load_tum_trajectory(write_temp("good", ok + "0.1 1 0 0 0 0 0 1 7 7 7\n"), traj, err)) << err;
}

// Drives the mission with an estimate that follows its reference exactly and compares what it
// publishes while tracking with the recorded trajectory (translated): at the segment start (what
// the rate-level controller reads) and across the MPC's 2 s preview.
TEST(TrackMission, PreviewSegmentsFollowTheRecordedFlight) {
  mission::SampledTrajectory traj;
  std::string err;
  ASSERT_TRUE(load_tum_trajectory(kFpv, traj, err)) << err;
  mission::TrackMissionParams p;
  ASSERT_TRUE(mission::track_window_fits(p, traj));
  mission::TrackMission m(p, traj);
  msg::StateEstimate x;
  x.valid = true;
  x.p_WB = Eigen::Vector3d(0.0, 0.0, 0.05);
  int64_t t = 0;
  int64_t track_t0 = -1;
  double sum_sq0 = 0.0, max_preview = 0.0;
  int n = 0;
  bool done = false;
  msg::MissionMode last = msg::MissionMode::Idle;
  std::vector<msg::MissionMode> modes{last};
  for (; t < 40 * kNsPerS && !done; t += 20 * kNsPerMs) {
    const mission::Mission::Output out = m.step({.estimate = x}, t);
    if (out.mode != last) modes.push_back(last = out.mode);
    done = out.done;
    if (out.mode == msg::MissionMode::Track) {
      if (track_t0 < 0) track_t0 = t;
      const double tt = ns_to_s(t - track_t0);
      const double e0 = (msg::sample(out.reference, t).p_W - m.trajectory_position(tt)).norm();
      sum_sq0 += e0 * e0;
      ++n;
      for (double tau = 0.0; tau <= 2.0; tau += 0.1) {
        const double e = (msg::sample(out.reference, t + s_to_ns(tau)).p_W - m.trajectory_position(tt + tau)).norm();
        max_preview = std::max(max_preview, e);
      }
    }
    x.p_WB = msg::sample(out.reference, t).p_W;
  }
  EXPECT_TRUE(done);
  const std::vector<msg::MissionMode> expected{msg::MissionMode::Idle, msg::MissionMode::Takeoff,
                                               msg::MissionMode::Hover, msg::MissionMode::Track,
                                               msg::MissionMode::Hover};
  EXPECT_EQ(modes, expected);
  EXPECT_NEAR(n * 0.02, p.track_s, 0.03);
  const double rms0 = std::sqrt(sum_sq0 / n);
  RecordProperty("fit_err_rms_at_start_mm", std::to_string(rms0 * 1e3));
  RecordProperty("fit_err_max_over_preview_mm", std::to_string(max_preview * 1e3));
  EXPECT_LT(rms0, 0.01);
  EXPECT_LT(max_preview, 0.05);  // 5.4 mm RMS at the start, 17.6 mm worst over the preview measured
}

}  // namespace
}  // namespace swiftlet::tasks
