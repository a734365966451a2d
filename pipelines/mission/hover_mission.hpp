// SPDX-License-Identifier: Apache-2.0
// The `hover` mission's state machine, run by the 50 Hz mission task: Idle (wait for a converged
// estimate) → Takeoff (min-jerk climb) → Hover (min-jerk to the waypoint, then hold) → Land
// (min-jerk down to just above the ground, then a slow constant-speed descent) → Landed once the
// estimate shows ground contact (motors off). Output: the reference segment to follow now.
#pragma once
#include <cstdint>

#include <Eigen/Core>

#include "core/msg/mission_status.hpp"
#include "core/msg/reference.hpp"
#include "core/msg/state_estimate.hpp"
#include "pipelines/mission/mission.hpp"
#include "pipelines/mission/land_descent.hpp"
#include "pipelines/mission/mode_clock.hpp"

namespace swiftlet::mission {

struct HoverMissionParams {
  double idle_s = 1.0;                 // wait for the EKF to settle before arming
  double takeoff_height_m = 1.5;       // above the start point
  double takeoff_time_s = 3.0;
  Eigen::Vector3d waypoint_offset_m = Eigen::Vector3d::Zero();  // hover waypoint, from above start
  double transfer_time_s = 3.0;        // min-jerk time to the waypoint
  double hover_time_s = 10.0;          // hold at the waypoint
  double land_time_s = 3.0;            // min-jerk descent to land_approach_height_m
  double land_approach_height_m = 0.15;
  double touchdown_speed_mps = 0.25;   // final constant-speed descent
  double touchdown_height_m = 0.05;    // estimate within this of the start height …
  double touchdown_hold_s = 0.3;       // … and nearly still for this long → Landed

  template <class V> void visit(V& v) {
    v.num("idle_s", idle_s, 0.0, 60.0, "time on the ground before take-off, s");
    v.num("takeoff_height_m", takeoff_height_m, 0.2, 50.0, "take-off height above the start, m");
    v.num("takeoff_time_s", takeoff_time_s, 0.5, 60.0, "take-off duration, s");
    v.num("waypoint_offset_m", waypoint_offset_m, -100.0, 100.0, "hover waypoint offset from above the start, m");
    v.num("transfer_time_s", transfer_time_s, 0.5, 60.0, "time to fly to the waypoint, s");
    v.num("hover_time_s", hover_time_s, 0.0, 3600.0, "hold time at the waypoint, s");
    v.num("land_time_s", land_time_s, 0.5, 60.0, "descent time to the approach height, s");
    v.num("land_approach_height_m", land_approach_height_m, 0.02, 5.0, "height where the slow descent begins, m");
    v.num("touchdown_speed_mps", touchdown_speed_mps, 0.05, 2.0, "final descent speed, m/s");
    v.num("touchdown_height_m", touchdown_height_m, 0.005, 1.0, "height counted as touching down, m");
    v.num("touchdown_hold_s", touchdown_hold_s, 0.0, 5.0, "time on the ground before motors off, s");
  }
};

class HoverMission final : public Mission {
 public:
  explicit HoverMission(const HoverMissionParams& params)
      : params_(params),
        land_({params.land_time_s, params.land_approach_height_m, params.touchdown_speed_mps, params.touchdown_height_m,
               params.touchdown_hold_s}) {}
  Output step(const Inputs& in, int64_t t_ns) override;
  msg::MissionMode mode() const { return clock_.mode(); }
  const Eigen::Vector3d& hover_point_W() const { return hover_point_W_; }

 private:
  HoverMissionParams params_;
  ModeClock clock_;
  IdleGate idle_;
  LandDescent land_;
  Eigen::Vector3d start_W_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d hover_point_W_ = Eigen::Vector3d::Zero();
  double yaw_ = 0.0;
  msg::ReferenceSegment ref_;
};

}  // namespace swiftlet::mission
