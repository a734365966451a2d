// SPDX-License-Identifier: Apache-2.0
#include "pipelines/mission/dodge_mission.hpp"

#include <algorithm>
#include <cmath>

#include "core/msg/time.hpp"

namespace swiftlet::mission {

DodgeMission::DodgeMission(const DodgeMissionParams& params)
    : params_(params),
      phases_(params.scenario == DodgeMissionParams::Scenario::FlyToGoal ? msg::MissionMode::FlyToGoal
                                                                         : msg::MissionMode::Hover),
      governor_(params.governor) {
  profile_.v = params.speed_mps;
  profile_.ramp_s = params.ramp_s;
  profile_.length_m = params.goal_offset_m.norm();
}

Eigen::Vector3d DodgeMission::line_W(double tau_s) const { return along_W(profile_.arc_m(tau_s)); }

Eigen::Vector3d DodgeMission::along_W(double arc_m) const {
  return hover_W_ + (goal_W_ - hover_W_).normalized() * std::clamp(arc_m, 0.0, profile_.length_m);
}

bool DodgeMission::cruise(double dt_s) {
  const double a = params_.speed_mps / params_.ramp_s;  // the ramps' mean acceleration
  const double left_m = profile_.length_m - arc_m_;
  const double target = std::min(governor_.limit(params_.speed_mps), std::sqrt(2.0 * a * std::max(0.0, left_m)));
  cruise_v_ = std::clamp(target, cruise_v_ - a * dt_s, cruise_v_ + a * dt_s);
  arc_m_ = std::min(profile_.length_m, arc_m_ + cruise_v_ * dt_s);
  return profile_.length_m - arc_m_ < 1e-3 && cruise_v_ < 0.05;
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
  // The governor: every avoidance report is one latency sample.
  for (const msg::AvoidanceStatus& a : in.avoidance) {
    if (a.perception_latency_ns >= 0) governor_.add(a.header.stamp_ns, a.perception_latency_ns);
  }
  if (governor_.update(t_ns).samples > 0) lowest_cap_mps_ = std::min(lowest_cap_mps_, governor_.state().cap_mps);
  const double dt_s = last_step_ns_ > 0 ? ns_to_s(t_ns - last_step_ns_) : 0.0;
  last_step_ns_ = t_ns;
  const bool governed = fly_to_goal && params_.governor.enabled;
  if (phases_.tracking() && governed) {
    if (cruise(dt_s)) {
      ref_ = hold_segment(goal_W_, yaw_, t_ns, true);
      phases_.finish_track(t_ns);
    } else {
      // The next 0.2 s at the current speed.
      ref_ = fit_quintic_segment([&](double s) { return along_W(arc_m_ + cruise_v_ * s); }, t_ns, 0.2);
      ref_.yaw0_rad = ref_.yaw1_rad = yaw_;
    }
  } else if (phases_.tracking()) {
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
