// SPDX-License-Identifier: Apache-2.0
#include "pipelines/mission/pampc_darkness_mission.hpp"

#include <cmath>
#include <numbers>

namespace swiftlet::mission {

namespace {

constexpr double kHalfPi = 0.5 * std::numbers::pi;

double smoothstep5(double u) { return u * u * u * (10.0 + u * (-15.0 + 6.0 * u)); }

// ∫₀ᵘ (cos ψ(w), sin ψ(w)) dw with ψ(w) = psi_in + π/2 S(w): 8-point Gauss–Legendre. The integrand
// is smooth and turns by at most π/2, so this is exact to ~1e-12 of the turn's length.
Eigen::Vector2d turn_integral(double psi_in, double u) {
  static constexpr std::array<double, 4> kX{0.1834346424956498, 0.5255324099163290, 0.7966664774136267,
                                            0.9602898564975363};
  static constexpr std::array<double, 4> kW{0.3626837833783620, 0.3137066458778873, 0.2223810344533745,
                                            0.1012285362903763};
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  for (size_t i = 0; i < kX.size(); ++i) {
    for (const double x : {-kX[i], kX[i]}) {
      const double psi = psi_in + kHalfPi * smoothstep5(0.5 * u * (1.0 + x));
      sum += kW[i] * Eigen::Vector2d(std::cos(psi), std::sin(psi));
    }
  }
  return 0.5 * u * sum;
}

}  // namespace

RoundedRectangle::RoundedRectangle(const Eigen::Vector3d& corner_W, const Eigen::Vector2d& sides_m, double corner_m)
    : z_(corner_W.z()) {
  const double a = sides_m.x(), b = sides_m.y(), d = corner_m;
  turn_m_ = d / turn_integral(0.0, 1.0).x();
  const Eigen::Vector2d w0 = corner_W.head<2>();
  const std::array<Eigen::Vector2d, 4> waypoint{w0, w0 + Eigen::Vector2d(a, 0.0), w0 + Eigen::Vector2d(a, b),
                                                w0 + Eigen::Vector2d(0.0, b)};
  const std::array<double, 4> side{a, b, a, b};
  const auto dir = [](int i) { return Eigen::Vector2d(std::cos(kHalfPi * i), std::sin(kHalfPi * i)); };
  double arc = 0.0;
  size_t n = 0;
  const auto add = [&](const Eigen::Vector2d& p0, double psi, double length, bool turn) {
    pieces_[n++] = Piece{arc, length, p0, psi, turn};
    arc += length;
  };
  add(w0 + 0.5 * a * dir(0), 0.0, 0.5 * a - d, false);
  for (int i = 0; i < 4; ++i) {
    const Eigen::Vector2d& w = waypoint[static_cast<size_t>((i + 1) % 4)];  // the turn after side i
    add(w - d * dir(i), kHalfPi * i, turn_m_, true);
    const double length = i < 3 ? side[static_cast<size_t>(i + 1)] - 2.0 * d : 0.5 * a - d;
    add(w + d * dir(i + 1), kHalfPi * (i + 1), length, false);
  }
  lap_m_ = arc;
}

Eigen::Vector3d RoundedRectangle::position(double arc_m) const {
  double s = std::fmod(arc_m, lap_m_);
  if (s < 0.0) s += lap_m_;
  size_t i = pieces_.size() - 1;
  while (i > 0 && s < pieces_[i].arc0_m) --i;
  const Piece& p = pieces_[i];
  const double ds = s - p.arc0_m;
  const Eigen::Vector2d dir(std::cos(p.psi_in), std::sin(p.psi_in));
  const Eigen::Vector2d xy = p.turn ? Eigen::Vector2d(p.p0 + turn_m_ * turn_integral(p.psi_in, ds / turn_m_))
                                    : Eigen::Vector2d(p.p0 + ds * dir);
  return Eigen::Vector3d(xy.x(), xy.y(), z_);
}

double RoundedRectangle::max_curvature_1pm() const { return kHalfPi * 1.875 / turn_m_; }  // max S' = 15/8

PampcDarknessMission::PampcDarknessMission(const PampcDarknessParams& params)
    : params_(params), track_(params.corner_W, params.sides_m, params.corner_m) {
  profile_.v = params.speed_mps;
  profile_.ramp_s = params.ramp_s;
  profile_.length_m = track_.lap_m() * params.laps;
}

const Eigen::Vector3d& PampcDarknessMission::spot_for(const Eigen::Vector3d& p_W) const {
  return (p_W - params_.spot_a_W).squaredNorm() <= (p_W - params_.spot_b_W).squaredNorm() ? params_.spot_a_W
                                                                                         : params_.spot_b_W;
}

PampcDarknessMission::Output PampcDarknessMission::step(const Inputs& in, int64_t t_ns) {
  const msg::StateEstimate& x = in.estimate;
  const TrackPhaseTimes times{params_.idle_s, params_.takeoff_time_s, params_.settle_s, params_.final_hover_s};
  // No heading in the air (B.5.2): the perception objective turns the vehicle. The segment's yaw
  // (the current one) only matters to the position-controller fallback, which ignores heading_free.
  const auto look_at_spot = [&](msg::ReferenceSegment seg, const Eigen::Vector3d& ahead_W) {
    seg.poi_W = spot_for(ahead_W);
    seg.has_poi = true;
    seg.heading_free = true;
    seg.yaw0_rad = seg.yaw1_rad = yaw_of(x.q_WB);
    return seg;
  };
  switch (phases_.advance(x, t_ns, times)) {
    case TrackPhases::Began::Takeoff:
      yaw_ = yaw_of(x.q_WB);
      ref_ = min_jerk_segment(x.p_WB, track_W(0.0), params_.takeoff_time_s, yaw_, t_ns);
      break;
    case TrackPhases::Began::SettleHover:
      break;  // the hover below holds the track's start
    case TrackPhases::Began::Nothing:
      if (phases_.idle()) ref_ = hold_segment(x.p_WB, yaw_of(x.q_WB), t_ns, false);
      break;
  }
  if (phases_.tracking()) {
    const double tau = phases_.track_time_s(t_ns);
    if (tau >= profile_.duration_s()) {
      phases_.finish_track(t_ns);
    } else {
      ref_ = look_at_spot(fit_quintic_segment([&](double s) { return track_W(tau + s); }, t_ns, params_.window_s),
                          track_W(tau + params_.lookahead_s));
    }
  }
  if (phases_.hovering()) {
    const Eigen::Vector3d p = phases_.final_hover() ? track_W(profile_.duration_s()) : track_W(0.0);
    ref_ = look_at_spot(hold_segment(p, yaw_, t_ns, true), p);
  }
  return phases_.output(ref_);
}

}  // namespace swiftlet::mission
