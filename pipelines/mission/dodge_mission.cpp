// SPDX-License-Identifier: Apache-2.0
#include "pipelines/mission/dodge_mission.hpp"

namespace swiftlet::mission {

DodgeMission::DodgeMission(const DodgeMissionParams& params)
    : params_(params),
      phases_(params.scenario == DodgeMissionParams::Scenario::FlyToGoal ? msg::MissionMode::FlyToGoal
                                                                         : msg::MissionMode::Hover) {
  profile_.v = params.speed_mps;
  profile_.ramp_s = params.ramp_s;
  profile_.length_m = params.goal_offset_m.norm();
}

Eigen::Vector3d DodgeMission::line_W(double tau_s) const {
  return hover_W_ + (goal_W_ - hover_W_).normalized() * profile_.arc_m(tau_s);
}

DodgeMission::Output DodgeMission::step(const Inputs& in, int64_t t_ns) {
  const msg::StateEstimate& x = in.estimate;
  const bool fly_to_goal = params_.scenario == DodgeMissionParams::Scenario::FlyToGoal;
  const TrackPhaseTimes times{params_.idle_s, params_.takeoff_time_s, params_.settle_s, params_.final_hover_s};
  switch (phases_.advance(x, t_ns, times)) {
    case TrackPhases::Began::Takeoff:
      yaw_ = yaw_of(x.q_WB);
      hover_W_ = x.p_WB + Eigen::Vector3d(0, 0, params_.takeoff_height_m);
      goal_W_ = fly_to_goal ? hover_W_ + params_.goal_offset_m : hover_W_;
      ref_ = min_jerk_segment(x.p_WB, hover_W_, params_.takeoff_time_s, yaw_, t_ns);
      break;
    case TrackPhases::Began::SettleHover:
      ref_ = hold_segment(hover_W_, yaw_, t_ns, true);
      break;
    case TrackPhases::Began::Nothing:
      if (phases_.idle()) ref_ = hold_segment(x.p_WB, yaw_of(x.q_WB), t_ns, false);
      break;
  }
  if (phases_.tracking()) {
    const double tau = phases_.track_time_s(t_ns);
    const double end_s = fly_to_goal ? profile_.duration_s() : params_.hover_s;
    if (tau >= end_s) {
      ref_ = hold_segment(goal_W_, yaw_, t_ns, true);
      phases_.finish_track(t_ns);
    } else if (fly_to_goal) {
      // The next 0.2 s of the line as one quintic (the controller samples it at 100 Hz).
      ref_ = fit_quintic_segment([&](double s) { return line_W(tau + s); }, t_ns, 0.2);
      ref_.yaw0_rad = ref_.yaw1_rad = yaw_;
    }
  }
  // The overlay: the newest avoidance status decides; the phase below runs on regardless.
  const bool was_dodging = dodging_;
  if (!in.avoidance.empty()) dodging_ = in.avoidance.back().active;
  Output out = phases_.output(ref_);
  if (dodging_) out.mode = msg::MissionMode::Dodge;
  out.mode_changed = out.mode_changed || dodging_ != was_dodging;
  return out;
}

}  // namespace swiftlet::mission
