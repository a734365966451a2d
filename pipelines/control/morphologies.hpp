// SPDX-License-Identifier: Apache-2.0
// Arm configurations by name (E.2, Fig. E.1) and the `morphology` key's syntax: X | H | O | T,
// four angles in degrees "a1,a2,a3,a4", or `random` — each servo at a random angle within its
// range, as the thesis' asymmetric flight (E.4.3), drawn from a seed and kept only if the vehicle
// can hover in it with margin. Pure functions.
#pragma once
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "core/msg/vehicle.hpp"

namespace swiftlet::control {

struct NamedMorphology {
  const char* name;
  std::array<double, 4> theta_rad;
};
// Fig. E.1's configurations in E.12's angles: X (θ_i = π/4), H (θ_1 = θ_3 = 0, θ_2 = θ_4 = π/2:
// front arms forward, rear arms back), O (θ_i = π: folded around the body) and T (θ_1 = θ_4 = π/2,
// θ_2 = θ_3 = 0: front arms to the sides, rear arms back). The thesis prints T as θ_1 = θ_3 = π/2,
// θ_2 = θ_4 = 0, which by E.12 is H turned by 90° (the vehicle's yaw aside, H itself); the T its
// text describes — the front clear, "rotors 1 and 2 nearer the CoG along x_b" working harder in
// hover (E.4.2), the front arms "to the side" for inspection — is the one above.
const std::array<NamedMorphology, 4>& thesis_morphologies();

// A parsed `morphology` value: fixed angles, or a random draw still to be made.
struct MorphologySpec {
  std::string text;                 // as written (X, H, O, T, random or the angles)
  bool random = false;
  std::array<double, 4> theta_rad{};
};
// false with `error` set for anything else, or angles outside the vehicle's servo range.
bool parse_morphology(std::string_view text, const msg::VehicleDescription& vehicle, MorphologySpec& out,
                      std::string& error);

// Random arm angles within the servo range in which the vehicle hovers with every rotor between
// f_min and hover_margin * f_max (rejection sampling, deterministic in `seed`); nullopt if none
// was found in 1000 draws.
std::optional<std::array<double, 4>> random_morphology(const msg::VehicleDescription& vehicle, uint64_t seed,
                                                       double hover_margin = 0.7);

// "a1,a2,a3,a4" in degrees, round-tripping through parse_morphology (17 significant digits).
std::string format_morphology_deg(const std::array<double, 4>& theta_rad);

// The spec's angles: fixed ones as they are, a random one drawn from `seed`.
std::optional<std::array<double, 4>> resolve_morphology(const MorphologySpec& spec, const msg::VehicleDescription& vehicle,
                                                        uint64_t seed);

}  // namespace swiftlet::control
