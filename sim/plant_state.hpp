// SPDX-License-Identifier: Apache-2.0
// Ground truth of the simulated vehicle after one plant step: what the sensor models sample and
// what tests and oracle setups compare against. B's origin is the geometric centre of the central
// body (not the CoG, which moves with the arms, E.1).
#pragma once
#include <array>
#include <cstdint>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace swiftlet::sim {

struct PlantState {
  int64_t t_ns = 0;
  Eigen::Vector3d p_WB = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_WB = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q_WB = Eigen::Quaterniond::Identity();
  Eigen::Vector3d omega_B = Eigen::Vector3d::Zero();
  Eigen::Vector3d a_WB = Eigen::Vector3d::Zero();  // acceleration of B's origin, in W
  Eigen::Vector3d f_B = Eigen::Vector3d::Zero();   // specific force a - g at B's origin (IMU), in B
  std::array<double, 4> theta_rad{};               // arm angles (E.2)
  std::array<double, 4> f_rotor_N{};               // actual rotor thrusts (E.5)
  bool on_ground = false;                          // some landing-gear point touches z = 0
};

}  // namespace swiftlet::sim
