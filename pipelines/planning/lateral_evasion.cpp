// SPDX-License-Identifier: Apache-2.0
#include "pipelines/planning/lateral_evasion.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>
#include <Eigen/LU>

#include "core/msg/time.hpp"

namespace swiftlet::planning {

namespace {

// The ellipsoid's support along the unit u: its half-extent from its centre in that direction,
// √(uᵀ A⁻¹ u) for {x : (x − c)ᵀ A (x − c) ≤ 1}.
double half_extent_m(const Ellipsoid& e, const Eigen::Vector3d& u) {
  return std::sqrt(std::max(0.0, u.dot(e.A.inverse() * u)));
}

}  // namespace

LateralEvasion::LateralEvasion(const LateralEvasionParams& params) : params_(params) {}

void LateralEvasion::reset() {
  t0_ns_ = -1;
  last_near_ns_ = -1;
  d_m_ = t_hat_s_ = 0.0;
}

EvasionOutput LateralEvasion::step(const EvasionInput& in) {
  EvasionOutput out;
  const Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  Eigen::Vector3d v_h = in.v_WB - in.v_WB.dot(up) * up;
  Eigen::Vector3d e1 = v_h.norm() >= params_.min_speed_mps ? v_h : in.heading_W - in.heading_W.dot(up) * up;
  if (e1.norm() < 1e-6) e1 = Eigen::Vector3d::UnitX();
  e1.normalize();
  const Eigen::Vector3d left = up.cross(e1);
  const double r_v = params_.vehicle_radius_m;

  // The obstacle that most needs clearing: in the corridor, not yet passed, least clearance.
  bool threat = false, near = false;
  double need_m = 0.0;
  Eigen::Vector3d away = left;
  for (const Obstacle& o : in.obstacles) {
    const Eigen::Vector3d r = o.ellipsoid.c - in.p_WB;
    const double x = r.dot(e1);
    const Eigen::Vector3d l = r - x * e1 - r.dot(up) * up;
    const double y = l.norm();
    const Eigen::Vector3d e_lat = y > 1e-3 ? Eigen::Vector3d(l / y) : left;
    const double w = half_extent_m(o.ellipsoid, e_lat);
    if (x + half_extent_m(o.ellipsoid, e1) + r_v <= 0.0) continue;  // passed
    if (std::abs(r.dot(up)) >= half_extent_m(o.ellipsoid, up) + r_v) continue;  // above or below
    const double corridor = w + r_v + params_.margin_m;
    out.clearance_m = std::min(out.clearance_m, y - (w + r_v));
    near = near || y < 2.0 * corridor;
    if (y < corridor && corridor - y > need_m) {
      threat = true;
      need_m = corridor - y;
      // Away from the obstacle's centre; head-on (y ≈ 0), to the left.
      away = y > 1e-3 ? Eigen::Vector3d(-e_lat) : left;
    }
  }
  if (near) last_near_ns_ = in.t_ns;

  // One side-step at a time: the next starts once the overlay has ended (re-planning from a
  // held side-step on an obstacle it is passing would only chase the tracker's noise).
  if (threat && !manoeuvring() && params_.accel_mps2 > 0.0) {
    // C.5–C.6: rest to rest laterally over d, longitudinal velocity kept.
    t0_ns_ = in.t_ns;
    p0_W_ = in.p_WB;
    v1_W_ = in.v_WB.dot(e1) * e1;
    e2_W_ = away;
    d_m_ = need_m;
    t_hat_s_ = std::sqrt(d_m_ / params_.accel_mps2);
    phase_ = Phase::Accelerate;
    out.started = true;
  }
  if (!manoeuvring()) return out;
  const double tau_s = ns_to_s(in.t_ns - t0_ns_);
  const bool held = last_near_ns_ >= 0 && ns_to_s(in.t_ns - last_near_ns_) <= params_.hold_s;
  if (phase_ == Phase::Hold && !held) {
    reset();
    return out;
  }
  // (C.6) in feedback form: the vehicle's own lateral state against the switching curve of the
  // double integrator (C.2), σ = d − p_2 − v_2|v_2|/(2ū): +ū while σ > 0, then −ū until v_2 = 0.
  // From rest this is exactly C.6's open-loop input (switch at t̂ = √(d/ū), rest at d at
  // t_s = 2t̂); a vehicle whose attitude lags switches where its state actually is rather than by
  // the clock, so the lag costs its delay once and no more.
  const double u = params_.accel_mps2;
  double p2 = (in.p_WB - p0_W_).dot(e2_W_), v2 = in.v_WB.dot(e2_W_), a2 = 0.0;
  const double lead = std::max(0.0, params_.switch_lead_s);
  const double p2_ahead = p2 + v2 * lead + 0.5 * u * lead * lead, v2_ahead = v2 + u * lead;
  if (phase_ == Phase::Accelerate && d_m_ - p2_ahead - v2_ahead * std::abs(v2_ahead) / (2.0 * u) <= 0.0) {
    phase_ = Phase::Decelerate;
  }
  // … and the braking ends as early, so the attitude is level again as the lateral speed vanishes.
  if (phase_ == Phase::Decelerate && v2 - u * lead <= 0.0) {
    phase_ = Phase::Hold;
    hold_ns_ = in.t_ns;
  }
  if (phase_ == Phase::Accelerate) a2 = u;
  if (phase_ == Phase::Decelerate) a2 = -u;
  if (phase_ == Phase::Hold) {
    // Held at d, eased out by ease_out_m (smoothstep 3e² − 2e³): (C.6) ends at rest exactly
    // tangent to the obstacle, and a vehicle tracking it to a centimetre would graze what it
    // passes slowly. It starts after the side-step, so it never speeds the manoeuvre up.
    const double e = std::min(1.0, ns_to_s(in.t_ns - hold_ns_) / params_.ease_s);
    p2 = d_m_ + params_.ease_out_m * e * e * (3.0 - 2.0 * e);
    v2 = e < 1.0 ? params_.ease_out_m * 6.0 * e * (1.0 - e) / params_.ease_s : 0.0;
    a2 = e < 1.0 ? params_.ease_out_m * (6.0 - 12.0 * e) / (params_.ease_s * params_.ease_s) : 0.0;
  }
  out.active = true;
  out.reference.header.stamp_ns = in.t_ns;
  out.reference.p_W = p0_W_ + v1_W_ * tau_s + p2 * e2_W_;
  out.reference.v_W = v1_W_ + v2 * e2_W_;
  out.reference.a_W = a2 * e2_W_;
  return out;
}

}  // namespace swiftlet::planning
