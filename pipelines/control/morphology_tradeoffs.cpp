// SPDX-License-Identifier: Apache-2.0
#include "pipelines/control/morphology_tradeoffs.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include <Eigen/LU>

#include "core/msg/gravity.hpp"
#include "pipelines/control/morphology_model.hpp"

namespace swiftlet::control {

namespace {

// The largest |τ| about body axis `axis` (1 roll, 2 pitch) in both senses with the hover thrust
// and no other torque: f = f_hover + τ g, g = A⁻¹ e_axis, until the first rotor reaches a limit.
double max_torque_Nm(const Eigen::Matrix4d& A_inv, const Eigen::Vector4d& f_hover, int axis, double f_min, double f_max) {
  const Eigen::Vector4d g = A_inv.col(axis);
  double up = std::numeric_limits<double>::infinity(), down = up;
  for (int i = 0; i < 4; ++i) {
    if (std::abs(g(i)) < 1e-12) continue;
    const double to_max = (f_max - f_hover(i)) / g(i), to_min = (f_min - f_hover(i)) / g(i);
    up = std::min(up, std::max(to_max, to_min));      // τ > 0: the limit reached first
    down = std::min(down, -std::min(to_max, to_min));  // τ < 0
  }
  return std::max(0.0, std::min(up, down));
}

}  // namespace

MorphologyTradeoff morphology_tradeoff(const msg::VehicleDescription& vehicle, const std::array<double, 4>& theta_rad) {
  MorphologyTradeoff t;
  t.theta_rad = theta_rad;
  const MorphologyModel m = compute_morphology(vehicle, theta_rad);
  const Eigen::Matrix4d A_inv = m.allocation.inverse();
  const Eigen::Vector4d f_hover = A_inv * Eigen::Vector4d(m.mass_kg * kGravity_mps2, 0.0, 0.0, 0.0);
  t.hover_feasible = (f_hover.array() >= vehicle.f_min_N).all() && (f_hover.array() <= vehicle.f_max_N).all();
  for (int i = 0; i < 4; ++i) {
    t.hover_thrust_N[static_cast<size_t>(i)] = f_hover(i);
    t.hover_power += std::pow(std::max(0.0, f_hover(i)), 1.5);
  }
  if (t.hover_feasible) {
    t.alpha_max_x_radps2 = max_torque_Nm(A_inv, f_hover, 1, vehicle.f_min_N, vehicle.f_max_N) / m.J_B(0, 0);
    t.alpha_max_y_radps2 = max_torque_Nm(A_inv, f_hover, 2, vehicle.f_min_N, vehicle.f_max_N) / m.J_B(1, 1);
  }
  double x_lo = std::numeric_limits<double>::infinity(), x_hi = -x_lo, y_lo = x_lo, y_hi = x_hi;
  for (const Eigen::Vector3d& r : m.r_rotor_B) {
    x_lo = std::min(x_lo, r.x());
    x_hi = std::max(x_hi, r.x());
    y_lo = std::min(y_lo, r.y());
    y_hi = std::max(y_hi, r.y());
  }
  t.size_x_m = x_hi - x_lo + 2.0 * vehicle.r_rot_m;
  t.size_y_m = y_hi - y_lo + 2.0 * vehicle.r_rot_m;
  return t;
}

NormalizedTradeoff normalized_to(const MorphologyTradeoff& m, const MorphologyTradeoff& x) {
  return {.alpha_x = m.alpha_max_x_radps2 / x.alpha_max_x_radps2,
          .alpha_y = m.alpha_max_y_radps2 / x.alpha_max_y_radps2,
          .size_x = x.size_x_m / m.size_x_m,
          .size_y = x.size_y_m / m.size_y_m,
          .endurance = x.hover_power / m.hover_power};
}

}  // namespace swiftlet::control
