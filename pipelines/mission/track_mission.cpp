// SPDX-License-Identifier: Apache-2.0
#include "pipelines/mission/track_mission.hpp"

#include <cmath>
#include <numbers>

#include "core/msg/reference_sampling.hpp"
#include "pipelines/mission/reference_building.hpp"

namespace swiftlet::mission {

bool track_window_fits(const TrackMissionParams& p, const SampledTrajectory& traj) {
  if (traj.empty()) return false;
  return traj.t_begin() + p.start_s + p.track_s + p.window_s <= traj.t_end() + 1e-9;
}

TrackMission::TrackMission(const TrackMissionParams& params, const SampledTrajectory& trajectory)
    : params_(params), traj_(trajectory) {}

Eigen::Vector3d TrackMission::trajectory_position(double t_track_s) const {
  return traj_.position(traj_.t_begin() + params_.start_s + t_track_s) + offset_W_;
}

// The trajectory from now over the preview window as one quintic (the MPC samples it over its
// whole horizon; position controllers read its start).
msg::ReferenceSegment TrackMission::track_segment(int64_t t_ns) const {
  const double t_track = clock_.in_mode_s(t_ns);
  msg::ReferenceSegment seg =
      fit_quintic_segment([&](double tau) { return trajectory_position(t_track + tau); }, t_ns, params_.window_s);
  const double t0 = traj_.t_begin() + params_.start_s + t_track;
  seg.yaw0_rad = traj_.yaw(t0) + yaw_offset_;
  seg.yaw1_rad = traj_.yaw(t0 + params_.window_s) + yaw_offset_;
  return seg;
}

TrackMission::Output TrackMission::step(const Inputs& in, int64_t t_ns) {
  const msg::StateEstimate& x = in.estimate;
  clock_.begin_step();
  const double t_mode = clock_.in_mode_s(t_ns);
  const double t_start = traj_.t_begin() + params_.start_s;
  switch (clock_.mode()) {
    case msg::MissionMode::Idle:
      ref_ = hold_segment(x.p_WB, yaw_of(x.q_WB), t_ns, false);
      if (idle_.passed(x, t_ns, params_.idle_s)) {
        const Eigen::Vector3d above = x.p_WB + Eigen::Vector3d(0, 0, params_.takeoff_height_m);
        offset_W_ = above - traj_.position(t_start);
        // Whole turns only: the recorded heading is kept, unwrapped to the nearest turn.
        const double yaw0 = traj_.yaw(t_start);
        yaw_offset_ = unwrap_near(yaw_of(x.q_WB), yaw0) - yaw0;
        ref_ = min_jerk_segment(x.p_WB, above, params_.takeoff_time_s, yaw_of(x.q_WB), t_ns);
        ref_.yaw1_rad = yaw0 + yaw_offset_;
        clock_.enter(msg::MissionMode::Takeoff, t_ns);
      }
      break;
    case msg::MissionMode::Takeoff:
      if (t_mode >= params_.takeoff_time_s) {
        ref_ = hold_segment(trajectory_position(0.0), traj_.yaw(t_start) + yaw_offset_, t_ns, true);
        clock_.enter(msg::MissionMode::Hover, t_ns);
      }
      break;
    case msg::MissionMode::Hover:
      if (!braking_done_ && t_mode >= params_.settle_s) {
        clock_.enter(msg::MissionMode::Track, t_ns);
        ref_ = track_segment(t_ns);
      }
      break;
    case msg::MissionMode::Track:
      if (t_mode < params_.track_s) {
        ref_ = track_segment(t_ns);
      } else {
        // Brake: min-jerk from the reference state in force to rest half a braking distance on.
        const msg::ReferenceState r = msg::sample(ref_, t_ns);
        planning::AxisState3 from, to;
        from.p = r.p_W;
        from.v = r.v_W;
        from.a = r.a_W;
        to.p = r.p_W + 0.5 * params_.brake_s * r.v_W;
        ref_ = min_jerk_segment(from, to, params_.brake_s, r.yaw_rad, r.yaw_rad, t_ns);
        clock_.enter(msg::MissionMode::Hover, t_ns);
        braking_done_ = true;
      }
      break;
    default:
      break;
  }
  return clock_.output(ref_, braking_done_ && clock_.mode() == msg::MissionMode::Hover && t_mode >= params_.brake_s + params_.hold_s);
}

}  // namespace swiftlet::mission
