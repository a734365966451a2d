// SPDX-License-Identifier: Apache-2.0
// Morphology model of the foldable quadrotor (App. E.3.1, E.3.3): for arm angles theta_i it gives
// the CoG offset from the geometric centre (E.1), the inertia tensor about the CoG (E.2–E.3), the
// rotor positions of E.12 and the allocation matrix f -> [T; tau_x; tau_y; tau_z] about the CoG
// (E.11–E.12 plus the rotor drag torque). Pure function, fixed-size Eigen only (callable in flight).
#pragma once
#include <array>

#include <Eigen/Core>

#include "core/msg/vehicle.hpp"

namespace swiftlet::control {

struct MorphologyModel {
  double mass_kg = 0.0;
  Eigen::Vector3d r_CoG_B = Eigen::Vector3d::Zero();  // CoG offset from the geometric centre (E.1)
  Eigen::Matrix3d J_B = Eigen::Matrix3d::Identity();  // inertia about the CoG, body axes (E.3)
  std::array<Eigen::Vector3d, 4> r_rotor_B{};         // rotor hub centres, from the geometric centre
  // Share of its thrust each rotor keeps in this morphology (overlap losses, rotor_overlap.hpp).
  std::array<double, 4> thrust_efficiency{1.0, 1.0, 1.0, 1.0};
  // Rows: collective thrust T, tau_x, tau_y, tau_z (about the CoG); columns: rotor thrusts f_i as
  // commanded, so each column carries its rotor's thrust_efficiency (the drag torque does not:
  // it follows the motor's effort).
  Eigen::Matrix4d allocation = Eigen::Matrix4d::Zero();
};

// Direction (in the body x-y plane) in which arm i points for angle theta: the E.12 positions
// r_i = pivot_i + b * arm_direction(i, theta_i). Arm i's zero angle differs per arm (arm 1 along
// +x, arm 2 along -y, arm 3 along -x, arm 4 along +y), so the yaw of arm i is theta_i + phase_i.
Eigen::Vector3d arm_direction_B(int i, double theta_rad);
// Pivot of arm i: (+l,+l), (+l,-l), (-l,-l), (-l,+l) (E.12).
Eigen::Vector3d arm_pivot_B(int i, double l_pivot_m);

// Modelling choices beyond the thesis text (all positions relative to the geometric centre, whose
// z = 0 is the arm plane):
//  - arm i's cuboid CoG lies at pivot_i + (b/2) * direction, z = 0; its long axis is the arm
//    direction, so E.2's R_z uses the arm's yaw theta_i + phase_i (a cuboid is symmetric under a
//    half turn, not a quarter turn, so the per-arm phase matters for arms 2 and 4);
//  - rotor i at the arm tip at z = +rotor_z_offset (rotors 1, 3) or -rotor_z_offset (2, 4);
//  - motor i directly below its rotor, stacked: z_mot = z_rot - (h_rot + h_mot) / 2;
//  - motor_tilt_rad is not modelled (the foldable platform has none).
// Overlap::Ignore leaves thrust_efficiency at 1 (a controller that does not know the losses).
enum class Overlap { Model, Ignore };
MorphologyModel compute_morphology(const msg::VehicleDescription& vehicle,
                                   const std::array<double, 4>& theta_rad, Overlap overlap = Overlap::Model);

}  // namespace swiftlet::control
