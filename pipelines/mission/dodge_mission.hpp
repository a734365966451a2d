// SPDX-License-Identifier: Apache-2.0
// The `dodge` mission's state machine (App. D.2.2), run by the 50 Hz mission task: take off, settle,
// then either hold the hover point for hover_s (scenario hover) or fly straight to a goal at
// speed_mps (fly_to_goal: D.2.2's 1.5 m/s, rest to rest with smooth ramps), hover, done in the
// air (TrackPhases). Objects are thrown at the vehicle meanwhile (the world's business).
//
// With governor.enabled (fly_to_goal), the cruise speed is capped live at the perception-latency
// model's safe speed from the avoidance's measured latency (SpeedGovernor, C.9): the line is then
// flown by integrating the capped speed rather than on the fixed rest-to-rest profile.
//
// The Dodge overlay: while the avoidance reports its overlay on (Inputs::avoidance, the newest
// status), the mode is Dodge and the rate loop flies the avoidance's commands; the phase below
// keeps its clock and its reference, which is the set-point the avoidance's attractive field pulls
// back to (planning::ObstacleAvoidance), so handing back is the overlay ending: the controller
// finds the vehicle near the reference it never stopped publishing.
#pragma once
#include <cstdint>
#include <limits>

#include <Eigen/Core>

#include "core/msg/mission_status.hpp"
#include "core/msg/reference.hpp"
#include "pipelines/mission/mission.hpp"
#include "pipelines/mission/reference_building.hpp"
#include "pipelines/mission/speed_governor.hpp"
#include "pipelines/mission/track_phases.hpp"

namespace swiftlet::mission {

struct DodgeMissionParams {
  enum class Scenario { Hover, FlyToGoal };
  // Where the obstacles come from: the event camera's asynchronous detector (App. D), or detections
  // bound from outside the flight graph (the simulator's range-limited oracle of a static obstacle,
  // `pillar.*`: App. C's closed-loop validation; onboard, another detector's).
  enum class Detector { Events, External };
  // Off: the flight graph builds no avoidance (the baseline the dodge test compares with: the
  // same throws, nothing dodges). The detector still runs and is scored.
  bool enabled = true;
  Detector detector = Detector::Events;
  Scenario scenario = Scenario::Hover;
  double idle_s = 1.0;
  double takeoff_height_m = 1.5;
  double takeoff_time_s = 3.0;
  double settle_s = 1.0;
  double hover_s = 8.0;  // scenario hover: the hold the throws arrive in
  // fly_to_goal: the goal from the hover point (W, m), the cruise speed and its ramps.
  Eigen::Vector3d goal_offset_m = Eigen::Vector3d(8.0, 0.0, 0.0);
  double speed_mps = 1.5;
  double ramp_s = 0.5;
  double final_hover_s = 1.5;
  // fly_to_goal: the latency-aware cap of the cruise speed (ours, App. C); off by default.
  SpeedGovernorParams governor;

  template <class V> void visit(V& v) {
    v.flag("enabled", enabled, "run the obstacle avoidance (false: the baseline, nothing dodges)");
    v.choice("detector", detector, {{"events", Detector::Events}, {"external", Detector::External}},
             "events: the event camera's detector | external: detections bound from outside the flight graph");
    v.choice("scenario", scenario, {{"hover", Scenario::Hover}, {"fly_to_goal", Scenario::FlyToGoal}},
             "hover | fly_to_goal");
    v.num("idle_s", idle_s, 0.0, 60.0, "time on the ground before take-off, s");
    v.num("takeoff_height_m", takeoff_height_m, 0.2, 50.0, "take-off height above the start, m");
    v.num("takeoff_time_s", takeoff_time_s, 0.5, 60.0, "take-off duration, s");
    v.num("settle_s", settle_s, 0.0, 60.0, "hover after take-off before the scenario, s");
    v.num("hover_s", hover_s, 0.0, 3600.0, "scenario hover: hold time at the hover point, s");
    v.num("goal_offset_m", goal_offset_m, -1000.0, 1000.0, "scenario fly_to_goal: goal from the hover point, m");
    v.num("speed_mps", speed_mps, 0.1, 20.0, "scenario fly_to_goal: cruise speed, m/s");
    v.num("ramp_s", ramp_s, 0.05, 10.0, "scenario fly_to_goal: speed ramp at each end, s");
    v.num("final_hover_s", final_hover_s, 0.0, 3600.0, "hover at the end before done, s");
    v.section("governor", governor);
  }
  template <class R> void valid(R& report) const {
    if (scenario == Scenario::FlyToGoal && goal_offset_m.norm() < speed_mps * ramp_s) {
      report("goal_offset_m", "the goal must be at least speed_mps * ramp_s away (the ramps' length)");
    }
  }
};

class DodgeMission final : public Mission {
 public:
  explicit DodgeMission(const DodgeMissionParams& params);
  Output step(const Inputs& in, int64_t t_ns) override;
  msg::MissionMode mode() const { return dodging_ ? msg::MissionMode::Dodge : phases_.mode(); }
  const Eigen::Vector3d& hover_point_W() const { return hover_W_; }
  const Eigen::Vector3d& goal_W() const { return goal_W_; }
  const SpeedGovernor* speed_governor() const override { return params_.governor.enabled ? &governor_ : nullptr; }
  double lowest_speed_cap_mps() const override { return lowest_cap_mps_; }
  // fly_to_goal with the governor: the speed commanded along the line now.
  double cruise_speed_mps() const { return cruise_v_; }

 private:
  Eigen::Vector3d line_W(double tau_s) const;
  Eigen::Vector3d along_W(double arc_m) const;
  // The governed cruise: the arc advanced at a speed that follows min(speed_mps, cap) within
  // the ramps' acceleration and brakes to stop at the goal; true at the goal.
  bool cruise(double dt_s);

  DodgeMissionParams params_;
  TrackPhases phases_;
  RestToRestProfile profile_;
  Eigen::Vector3d hover_W_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d goal_W_ = Eigen::Vector3d::Zero();
  double yaw_ = 0.0;
  bool dodging_ = false;
  msg::ReferenceSegment ref_;
  SpeedGovernor governor_;
  double arc_m_ = 0.0, cruise_v_ = 0.0, lowest_cap_mps_ = std::numeric_limits<double>::infinity();
  int64_t last_step_ns_ = 0;
};

}  // namespace swiftlet::mission
