// SPDX-License-Identifier: Apache-2.0
// Shared fixtures for the control tests: a vehicle resembling config/vehicles/foldable_580g and
// the arm angles of the X/H/O/T morphologies (DESIGN §9, E.2).
#pragma once
#include <array>
#include <numbers>
#include <random>

#include "core/msg/vehicle.hpp"

namespace swiftlet::control::test {

inline msg::VehicleDescription foldable_vehicle() {
  msg::VehicleDescription v;
  v.name = "foldable_test";
  v.m_body_kg = 0.446;
  v.l_body_m = 0.09;
  v.h_body_m = 0.04;
  v.m_arm_kg = 0.01;
  v.l_pivot_m = 0.04;
  v.b_arm_m = 0.115;
  v.w_arm_m = 0.015;
  v.h_arm_m = 0.008;
  v.m_mot_kg = 0.019;
  v.r_mot_m = 0.0115;
  v.h_mot_m = 0.015;
  v.m_rot_kg = 0.0045;
  v.r_rot_m = 0.0635;
  v.h_rot_m = 0.005;
  v.k_drag_m = 0.016;
  v.alpha_s = 0.03;
  v.f_min_N = 0.0;
  v.f_max_N = 4.0;
  return v;
}

constexpr double kPi = std::numbers::pi;
constexpr std::array<double, 4> kThetaX{kPi / 4, kPi / 4, kPi / 4, kPi / 4};
constexpr std::array<double, 4> kThetaH{0.0, kPi / 2, 0.0, kPi / 2};
constexpr std::array<double, 4> kThetaO{kPi, kPi, kPi, kPi};
constexpr std::array<double, 4> kThetaT{kPi / 2, 0.0, kPi / 2, 0.0};

// Random arm angles within the servo range (about 170 degrees, here [0, pi]).
inline std::array<double, 4> random_theta(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(0.0, kPi);
  return {u(rng), u(rng), u(rng), u(rng)};
}

}  // namespace swiftlet::control::test
