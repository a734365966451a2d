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
  const TrackPhaseTimes times{params_.idle_s, params_.takeoff_time_s, params_.settle_s, params_.final_hover_s};
  switch (phases_.advance(x, t_ns, times)) {
    case TrackPhases::Began::Takeoff: {
      const Eigen::Vector2d d = x.p_WB.head<2>() - params_.poi_W.head<2>();
      phi0_rad_ = d.norm() > 1e-6 ? std::atan2(d.y(), d.x()) : 0.0;
      start_W_ = circle_W(0.0);
      planning::AxisState3 from, to;
      from.p = x.p_WB;
      to.p = start_W_;
      // Take-off without the point of interest: it only comes into view on the way up.
      ref_ = min_jerk_segment(from, to, params_.takeoff_time_s, yaw_of(x.q_WB), phi(0.0) + std::numbers::pi, t_ns);
      break;
    }
    case TrackPhases::Began::SettleHover:
      ref_ = with_poi(hold_segment(start_W_, phi(0.0) + std::numbers::pi, t_ns, true));
      break;
    case TrackPhases::Began::Nothing:
      if (phases_.idle()) ref_ = hold_segment(x.p_WB, yaw_of(x.q_WB), t_ns, false);
      break;
  }
  if (phases_.tracking()) {
    const double tau = phases_.track_time_s(t_ns);
    if (tau >= profile_.duration_s()) {
      ref_ = with_poi(hold_segment(circle_W(tau), ref_.yaw0_rad, t_ns, true));
      phases_.finish_track(t_ns);
    } else {
      ref_ = with_poi(fit_quintic_segment([&](double s) { return circle_W(tau + s); }, t_ns, params_.window_s));
      // Facing the point of interest from the reference position: yaw = φ + π, unwrapped (a
      // window can turn by more than π). At constant speed φ turns at the constant rate v/r,
      // which is the segment's linear yaw.
      ref_.yaw0_rad = phi(tau) + std::numbers::pi;
      ref_.yaw1_rad = phi(tau + params_.window_s) + std::numbers::pi;
    }
  }
  return phases_.output(ref_);
}

}  // namespace swiftlet::mission
