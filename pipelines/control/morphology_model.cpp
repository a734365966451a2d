// SPDX-License-Identifier: Apache-2.0
#include "pipelines/control/morphology_model.hpp"

#include <cmath>
#include <numbers>

#include <Eigen/Geometry>

#include "pipelines/control/rotor_overlap.hpp"

namespace swiftlet::control {
namespace {

constexpr std::array<double, 4> kArmPhase{0.0, -std::numbers::pi / 2.0, std::numbers::pi,
                                          std::numbers::pi / 2.0};
constexpr std::array<double, 4> kPivotSignX{1.0, 1.0, -1.0, -1.0};
constexpr std::array<double, 4> kPivotSignY{1.0, -1.0, -1.0, 1.0};
constexpr std::array<double, 4> kRotorZSign{1.0, -1.0, 1.0, -1.0};

// Solid cylinder with its axis along z (motors and rotors, E.3.1).
Eigen::Matrix3d cylinder_inertia(double m, double r, double h) {
  const double j_xy = m / 12.0 * (3.0 * r * r + h * h);
  return Eigen::Vector3d(j_xy, j_xy, m / 12.0 * 6.0 * r * r).asDiagonal();
}

// Parallel-axis term of E.3: -m [d]x^2 = m (|d|^2 I - d d^T), d from the CoG to the part's CoG.
Eigen::Matrix3d steiner(double m, const Eigen::Vector3d& d) {
  return m * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose());
}

}  // namespace

Eigen::Vector3d arm_direction_B(int i, double theta_rad) {
  const double psi = theta_rad + kArmPhase[static_cast<size_t>(i)];
  return {std::cos(psi), std::sin(psi), 0.0};
}

Eigen::Vector3d arm_pivot_B(int i, double l_pivot_m) {
  const auto k = static_cast<size_t>(i);
  return {kPivotSignX[k] * l_pivot_m, kPivotSignY[k] * l_pivot_m, 0.0};
}

MorphologyModel compute_morphology(const msg::VehicleDescription& v,
                                   const std::array<double, 4>& theta_rad, Overlap overlap) {
  MorphologyModel m;
  const double b = v.b_arm_m;

  std::array<Eigen::Vector3d, 4> r_arm;
  std::array<Eigen::Vector3d, 4> r_mot;
  std::array<Eigen::Matrix3d, 4> J_arm;
  const Eigen::Matrix3d J_arm_local =
      Eigen::Vector3d(v.w_arm_m * v.w_arm_m + v.h_arm_m * v.h_arm_m,
                      v.h_arm_m * v.h_arm_m + b * b, v.w_arm_m * v.w_arm_m + b * b)
          .asDiagonal() *
      (v.m_arm_kg / 12.0);
  for (int i = 0; i < 4; ++i) {
    const auto k = static_cast<size_t>(i);
    const Eigen::Vector3d pivot = arm_pivot_B(i, v.l_pivot_m);
    const Eigen::Vector3d dir = arm_direction_B(i, theta_rad[k]);
    r_arm[k] = pivot + 0.5 * b * dir;
    m.r_rotor_B[k] = pivot + b * dir;
    m.r_rotor_B[k].z() = kRotorZSign[k] * v.rotor_z_offset_m;
    r_mot[k] = m.r_rotor_B[k];
    r_mot[k].z() -= 0.5 * (v.h_rot_m + v.h_mot_m);
    // E.2: the arm's body-frame rotation is R_z(psi) with psi the arm's yaw; its columns are the
    // arm direction, the in-plane normal and z.
    Eigen::Matrix3d R_z;
    R_z << dir.x(), -dir.y(), 0.0, dir.y(), dir.x(), 0.0, 0.0, 0.0, 1.0;
    J_arm[k] = R_z * J_arm_local * R_z.transpose();
  }

  // E.1.
  m.mass_kg = v.m_body_kg + 4.0 * (v.m_arm_kg + v.m_mot_kg + v.m_rot_kg);
  Eigen::Vector3d moment = v.m_body_kg * v.r_body_m;
  for (size_t k = 0; k < 4; ++k) {
    moment += v.m_arm_kg * r_arm[k] + v.m_mot_kg * r_mot[k] + v.m_rot_kg * m.r_rotor_B[k];
  }
  m.r_CoG_B = moment / m.mass_kg;

  // E.3.
  const double l2 = v.l_body_m * v.l_body_m;
  const double h2 = v.h_body_m * v.h_body_m;
  const Eigen::Matrix3d J_body =
      Eigen::Vector3d(h2 + l2, h2 + l2, 2.0 * l2).asDiagonal() * (v.m_body_kg / 12.0);
  const Eigen::Matrix3d J_mot = cylinder_inertia(v.m_mot_kg, v.r_mot_m, v.h_mot_m);
  const Eigen::Matrix3d J_rot = cylinder_inertia(v.m_rot_kg, v.r_rot_m, v.h_rot_m);
  m.J_B = J_body + steiner(v.m_body_kg, v.r_body_m - m.r_CoG_B);
  for (size_t k = 0; k < 4; ++k) {
    m.J_B += J_arm[k] + steiner(v.m_arm_kg, r_arm[k] - m.r_CoG_B);
    m.J_B += J_mot + steiner(v.m_mot_kg, r_mot[k] - m.r_CoG_B);
    m.J_B += J_rot + steiner(v.m_rot_kg, m.r_rotor_B[k] - m.r_CoG_B);
  }
  m.J_B = 0.5 * (m.J_B + m.J_B.transpose());

  // E.11–E.12 with the thrust axis t_i of each rotor: torque (r_i - r_CoG) x f_i t_i plus the
  // drag torque -spin_i k f_i t_i. Untilted, t_i = e_z and this is E.12's M_xy plus the usual yaw
  // row. Tilted motors (A.4.1) lean t_i about the arm by motor_tilt_rad, in the sense of the
  // rotor's spin, so the lever arm adds to the drag torque: about 3x the yaw authority for a
  // cos(15°) = 3.4% loss of collective thrust. (Their in-plane forces cancel at equal thrusts.)
  if (overlap == Overlap::Model) m.thrust_efficiency = rotor_thrust_efficiency(v, m.r_rotor_B);
  const double ca = std::cos(v.motor_tilt_rad), sa = std::sin(v.motor_tilt_rad);
  for (int i = 0; i < 4; ++i) {
    const auto k = static_cast<size_t>(i);
    const Eigen::Vector3d d = m.r_rotor_B[k] - m.r_CoG_B;
    const Eigen::Vector3d dir = arm_direction_B(i, theta_rad[k]);
    const Eigen::Vector3d normal(-dir.y(), dir.x(), 0.0);  // in-plane normal of the arm, e_z x dir
    const Eigen::Vector3d t = -v.spin[k] * sa * normal + ca * Eigen::Vector3d::UnitZ();
    const double eta = m.thrust_efficiency[k];
    const Eigen::Vector3d tau = eta * d.cross(t) - v.spin[k] * v.k_drag_m * t;
    m.allocation(0, i) = eta * t.z();
    m.allocation.block<3, 1>(1, i) = tau;
  }
  return m;
}

}  // namespace swiftlet::control
