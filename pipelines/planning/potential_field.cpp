// SPDX-License-Identifier: Apache-2.0
#include "pipelines/planning/potential_field.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

namespace swiftlet::planning {

double repulsive_profile(double eta_m, double eta0_m, double gamma_per_m) {
  if (eta_m >= eta0_m) return 0.0;
  const double eta = std::max(eta_m, 0.0);  // inside the vehicle radius: the full k_r
  // (1 − e^{γη}) / (1 − e^{γη_0}) = expm1(γη) / expm1(γη_0), exact also for small γη.
  if (std::abs(gamma_per_m * eta0_m) < 1e-9) return 1.0 - eta / eta0_m;
  return 1.0 - std::expm1(gamma_per_m * eta) / std::expm1(gamma_per_m * eta0_m);
}

ObstacleTerm repulsive_force(const Obstacle& obstacle, const Eigen::Vector3d& p_WB, const Eigen::Vector3d& heading_W,
                             const PotentialFieldParams& params) {
  ObstacleTerm term;
  term.k_r = params.k_r0 * std::exp(-params.lambda_decay_per_s * std::max(obstacle.age_s, 0.0));  // D.20
  term.expired = term.k_r < params.k_r_tau_ratio * params.k_r0;
  const EllipsoidClosestPoint cp = closest_point(obstacle.ellipsoid, p_WB);
  term.eta_m = cp.distance_m - params.vehicle_radius_m;
  term.closest_W = cp.x;
  if (term.expired) return term;
  const double profile = repulsive_profile(term.eta_m, params.eta0_m, params.gamma_per_m);
  const double speed = obstacle.v_W.norm();
  if (profile == 0.0 || speed == 0.0) return term;  // D.19: a resting obstacle does not repel

  // D.16: ∇η_i is the outward normal at the closest point (the signed distance's gradient, also
  // from inside), so θ_i is perpendicular to both the line of sight and the obstacle's velocity;
  // Away takes ∇η_i's part perpendicular to the velocity instead (RepulsiveDirection).
  const Eigen::Vector3d v_hat = obstacle.v_W / speed;
  const Eigen::Vector3d dir = params.direction == RepulsiveDirection::Cross
                                  ? Eigen::Vector3d(cp.normal.cross(v_hat))
                                  : Eigen::Vector3d(cp.normal - cp.normal.dot(v_hat) * v_hat);
  const double sin_angle = dir.norm();
  Eigen::Vector3d theta;
  if (sin_angle >= params.min_cross_sin && sin_angle > 0.0) {
    theta = dir / sin_angle;
  } else {
    // Head-on: any direction ⟂ ẋ_i dodges; up is the one a quadrotor accelerates best in (the
    // thesis' reason for F_z = |F_z|), sideways if the obstacle falls vertically.
    term.cross_fallback = true;
    const Eigen::Vector3d up = Eigen::Vector3d::UnitZ() - v_hat.z() * v_hat;
    theta = up.norm() > 1e-3 ? up.normalized() : Eigen::Vector3d(Eigen::Vector3d::UnitZ().cross(heading_W)).normalized();
  }
  // D.17: no push along the heading (not renormalized, as in the thesis: θ along the heading
  // gives no force).
  const double h_norm = heading_W.norm();
  if (h_norm > 0.0) {
    const Eigen::Vector3d h = heading_W / h_norm;
    theta -= theta.dot(h) * h;
  }
  term.F_r_W = speed * term.k_r * profile * theta;  // D.19
  term.F_r_W.z() = std::abs(term.F_r_W.z());         // upward only
  return term;
}

Eigen::Vector3d attractive_force(const Eigen::Vector3d& e_W, const PotentialFieldParams& params) {
  const double e = e_W.norm();
  if (e == 0.0) return Eigen::Vector3d::Zero();
  const double scale = e >= params.e0_m ? 1.0 : std::pow(e / params.e0_m, params.gamma_a);
  return params.k_a_mps * scale / e * e_W;
}

PotentialFieldOutput PotentialField::step(const PotentialFieldInput& in, double dt_s) {
  PotentialFieldOutput out;
  const size_t n = std::min(in.obstacles.size(), static_cast<size_t>(kMaxObstacles));
  out.n_terms = static_cast<int>(n);
  out.n_dropped = static_cast<int>(in.obstacles.size() - n);
  for (size_t i = 0; i < n; ++i) {
    out.terms[i] = repulsive_force(in.obstacles[i], in.p_WB, in.heading_W, params_);
    out.F_r_W += out.terms[i].F_r_W;  // D.21
  }
  out.F_a_W = attractive_force(in.p_goal_W - in.p_WB, params_);
  out.F_total_W = out.F_a_W + out.F_r_W;

  Eigen::Vector3d v = out.F_total_W;  // D.26
  if (params_.output_mode != 0) {
    if (!started_) v_cmd_W_ = in.v_WB;
    const double per_mass = params_.output_mode == 2 ? 1.0 / params_.mass_kg : 1.0;
    v = v_cmd_W_ + per_mass * dt_s * out.F_total_W;  // D.25 / D.24, integrated
  }
  const double speed = v.norm();
  if (speed > params_.v_max_mps) {
    v *= params_.v_max_mps / speed;  // keeps the direction; the integrators do not wind up
    out.saturated = true;
  }
  v_cmd_W_ = v;
  started_ = true;
  out.v_cmd_W = v;
  return out;
}

}  // namespace swiftlet::planning
