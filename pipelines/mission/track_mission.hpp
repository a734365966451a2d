// SPDX-License-Identifier: Apache-2.0
// The `track` mission: fly a recorded trajectory (e.g. the human-piloted UZH-FPV flight, up to
// 4.7 m/s) as the reference. Idle (estimate settles) → Takeoff (min-jerk climb) → Hover (settle
// at the trajectory's start, translated to sit above the take-off point) → Track (segments fitted
// over the MPC's preview window to the trajectory from start_s on) → Hover (min-jerk brake to
// rest, hold) → done, in the air. The trajectory keeps its world orientation; heading follows
// the recorded yaw.
#pragma once
#include <cstdint>
#include <string>

#include <Eigen/Core>

#include "pipelines/mission/mission.hpp"
#include "pipelines/mission/mode_clock.hpp"
#include "pipelines/mission/sampled_trajectory.hpp"

namespace swiftlet::mission {

struct TrackMissionParams {
  std::string file;                 // TUM trajectory (t x y z qx qy qz qw); relative: to config/missions/
  double start_s = 1.0;             // trajectory time (from its first sample) where tracking starts
  double track_s = 16.0;            // how long to track
  double idle_s = 1.0;
  double takeoff_height_m = 1.5;
  double takeoff_time_s = 3.0;
  double settle_s = 1.0;            // hover at the start before tracking
  double window_s = 2.2;            // fitted preview: the MPC horizon (2 s) plus margin
  double brake_s = 2.0;             // min-jerk from the trajectory's last state to rest
  double hold_s = 1.0;              // hover after braking, then done

  template <class V> void visit(V& v) {
    v.text("file", file, "TUM trajectory file (t x y z qx qy qz qw), relative to config/missions/");
    v.num("start_s", start_s, 0.0, 1e5, "trajectory time where tracking starts, s after its first sample");
    v.num("track_s", track_s, 0.1, 1e5, "tracking duration, s");
    v.num("idle_s", idle_s, 0.0, 60.0, "time on the ground before take-off, s");
    v.num("takeoff_height_m", takeoff_height_m, 0.2, 50.0, "take-off height above the start, m");
    v.num("takeoff_time_s", takeoff_time_s, 0.5, 60.0, "take-off duration, s");
    v.num("settle_s", settle_s, 0.0, 60.0, "hover at the trajectory start before tracking, s");
    v.num("window_s", window_s, 0.1, 10.0, "preview window each published segment is fitted over, s");
    v.num("brake_s", brake_s, 0.5, 20.0, "min-jerk time from the last tracked state to rest, s");
    v.num("hold_s", hold_s, 0.0, 60.0, "hover after braking before the mission is done, s");
  }
};

class TrackMission final : public Mission {
 public:
  // `trajectory` must cover [t_begin + start_s, t_begin + start_s + track_s + window_s].
  TrackMission(const TrackMissionParams& params, const SampledTrajectory& trajectory);
  Output step(const Inputs& in, int64_t t_ns) override;

  // The reference position of the trajectory at tracking time t_track_s (translated), for scoring.
  Eigen::Vector3d trajectory_position(double t_track_s) const;

 private:
  msg::ReferenceSegment track_segment(int64_t t_ns) const;

  TrackMissionParams params_;
  const SampledTrajectory& traj_;
  ModeClock clock_;
  IdleGate idle_;
  bool braking_done_ = false;
  Eigen::Vector3d offset_W_ = Eigen::Vector3d::Zero();  // trajectory → world translation
  double yaw_offset_ = 0.0;                             // recorded yaw unwrapped near the vehicle's
  msg::ReferenceSegment ref_;
};

// Covers the tracked part of the trajectory? (Config check before anything flies.)
bool track_window_fits(const TrackMissionParams& params, const SampledTrajectory& trajectory);

}  // namespace swiftlet::mission
