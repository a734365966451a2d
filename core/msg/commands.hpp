// SPDX-License-Identifier: Apache-2.0
#pragma once
#include <array>

#include <Eigen/Core>

#include "core/msg/header.hpp"

namespace swiftlet::msg {

// Outer loop -> rate loop: mass-normalized collective thrust and desired body rates.
struct RateThrustCommand {
  Header header;
  double c_mps2 = 0.0;                                      // collective thrust / mass
  Eigen::Vector3d omega_B_des = Eigen::Vector3d::Zero();    // rad/s
  Eigen::Vector3d omega_dot_B_des = Eigen::Vector3d::Zero();  // rad/s², feed-forward of (E.9)
  bool armed = false;                                       // false: motors off
};

// Rate loop -> motors: desired thrust of each rotor, N (rotor order of E.12).
struct MotorCommand {
  Header header;
  std::array<double, 4> f_des_N{};
  bool armed = false;
};

// Desired arm angles theta_i (E.2), rad; the servo model/driver slews towards them.
struct ArmCommand {
  Header header;
  std::array<double, 4> theta_rad{};
};

}  // namespace swiftlet::msg
