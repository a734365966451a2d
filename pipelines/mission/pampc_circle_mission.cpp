// SPDX-License-Identifier: Apache-2.0
#include "pipelines/mission/pampc_circle_mission.hpp"

#include <cmath>
#include <numbers>

namespace swiftlet::mission {

PampcCircleMission::PampcCircleMission(const PampcCircleParams& params) : params_(params) {
  profile_.v = params.speed_mps;
  profile_.ramp_s = params.ramp_s;
  profile_.length_m = 2.0 * std::numbers::pi * params.radius_m * params.laps;
}

double PampcCircleMission::phi(double tau_s) const { return phi0_rad_ + profile_.arc_m(tau_s) / params_.radius_m; }

Eigen::Vector3d PampcCircleMission::circle_W(double tau_s) const {
  const double phi = this->phi(tau_s);
  return Eigen::Vector3d(params_.poi_W.x() + params_.radius_m * std::cos(phi),
                         params_.poi_W.y() + params_.radius_m * std::sin(phi), params_.height_m);
}

msg::ReferenceSegment PampcCircleMission::with_poi(msg::ReferenceSegment seg) const {
  seg.poi_W = params_.poi_W;
  seg.has_poi = true;
  return seg;
}

PampcCircleMission::Output PampcCircleMission::step(const Inputs& in, int64_t t_ns) {
  const msg::StateEstimate& x = in.estimate;
  clock_.begin_step();
  const double t_mode = clock_.in_mode_s(t_ns);
  switch (clock_.mode()) {
    case msg::MissionMode::Idle:
      ref_ = hold_segment(x.p_WB, yaw_of(x.q_WB), t_ns, false);
      if (idle_.passed(x, t_ns, params_.idle_s)) {
        const Eigen::Vector2d d = x.p_WB.head<2>() - params_.poi_W.head<2>();
        phi0_rad_ = d.norm() > 1e-6 ? std::atan2(d.y(), d.x()) : 0.0;
        start_W_ = circle_W(0.0);
        planning::AxisState3 from, to;
        from.p = x.p_WB;
        to.p = start_W_;
        // Take-off without the point of interest: it only comes into view on the way up.
        ref_ = min_jerk_segment(from, to, params_.takeoff_time_s, yaw_of(x.q_WB), phi(0.0) + std::numbers::pi, t_ns);
        clock_.enter(msg::MissionMode::Takeoff, t_ns);
      }
      break;
    case msg::MissionMode::Takeoff:
      if (t_mode >= params_.takeoff_time_s) {
        ref_ = with_poi(hold_segment(start_W_, phi(0.0) + std::numbers::pi, t_ns, true));
        clock_.enter(msg::MissionMode::Hover, t_ns);
      }
      break;
    case msg::MissionMode::Hover:
      if (final_hover_) {
        done_ = done_ || t_mode >= params_.final_hover_s;
      } else if (t_mode >= params_.settle_s) {
        clock_.enter(msg::MissionMode::Track, t_ns);
      }
      break;
    default:
      break;
  }
  if (clock_.mode() == msg::MissionMode::Track) {
    const double tau = clock_.in_mode_s(t_ns);
    if (tau >= profile_.duration_s()) {
      ref_ = with_poi(hold_segment(circle_W(tau), ref_.yaw0_rad, t_ns, true));
      final_hover_ = true;
      clock_.enter(msg::MissionMode::Hover, t_ns);
    } else {
      ref_ = with_poi(fit_quintic_segment([&](double s) { return circle_W(tau + s); }, t_ns, params_.window_s));
      // Facing the point of interest from the reference position: yaw = φ + π, unwrapped (a
      // window can turn by more than π). At constant speed φ turns at the constant rate v/r,
      // which is the segment's linear yaw.
      ref_.yaw0_rad = phi(tau) + std::numbers::pi;
      ref_.yaw1_rad = phi(tau + params_.window_s) + std::numbers::pi;
    }
  }
  return clock_.output(ref_, done_);
}

}  // namespace swiftlet::mission
