// SPDX-License-Identifier: Apache-2.0
// The morphing trade-offs of Sec. E.4.2 (Fig. E.5) from the morphology model: per arm
// configuration, the largest roll and pitch angular acceleration the vehicle can produce while
// hovering (the torque about the axis at which the first rotor saturates while the others keep
// the hover thrust and no other torque, divided by the inertia about that axis; the smaller of
// the two senses), the propeller tip-to-tip size along x_B and y_B, and the hover power (∝ Σ ω³,
// f ∝ ω²: Σ f^{3/2}), each also normalized to X as Fig. E.5 plots them (sizes and power inverted,
// so > 1 is better than X everywhere). Propeller overlap losses (E.4.2, rotor_overlap.hpp) enter
// through the morphology model's allocation: the hover thrusts, and so the power, include them.
// Pure functions; `swiftlet morph tradeoffs`.
#pragma once
#include <array>
#include <vector>

#include "core/msg/vehicle.hpp"
#include "pipelines/control/morphologies.hpp"

namespace swiftlet::control {

// The thesis' configurations by name are in morphologies.hpp.


struct MorphologyTradeoff {
  std::array<double, 4> theta_rad{};
  bool hover_feasible = false;            // the hover thrusts lie within [f_min, f_max]
  std::array<double, 4> hover_thrust_N{};
  double alpha_max_x_radps2 = 0.0;        // roll
  double alpha_max_y_radps2 = 0.0;        // pitch
  double size_x_m = 0.0, size_y_m = 0.0;  // tip to tip
  double hover_power = 0.0;               // Σ f_i^{3/2}, N^{3/2} (∝ the rotors' Σ ω³)
};

MorphologyTradeoff morphology_tradeoff(const msg::VehicleDescription& vehicle, const std::array<double, 4>& theta_rad);

// Fig. E.5's axes: each value over X's (sizes and power: X's over it).
struct NormalizedTradeoff {
  double alpha_x = 0.0, alpha_y = 0.0, size_x = 0.0, size_y = 0.0, endurance = 0.0;
};
NormalizedTradeoff normalized_to(const MorphologyTradeoff& m, const MorphologyTradeoff& x);

}  // namespace swiftlet::control
