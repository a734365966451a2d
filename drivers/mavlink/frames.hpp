// SPDX-License-Identifier: Apache-2.0
// The one place where Swiftlet's frames meet PX4's: W is ENU-like (z up) and the body FLU
// (x forward, y left, z up); MAVLink/PX4 use NED for the local frame and FRD for the body.
//   v_NED = (v_E→N: y, x, −z)       v_FRD = (x, −y, −z)
//   R_NED_FRD = R_NED_ENU · R_ENU_FLU · R_FLU_FRD, with R_NED_ENU = [[0,1,0],[1,0,0],[0,0,−1]]
//   and R_FLU_FRD = diag(1, −1, −1) (both their own inverses).
#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace swiftlet::drivers::mavlink {

inline Eigen::Vector3d ned_from_enu(const Eigen::Vector3d& v) { return {v.y(), v.x(), -v.z()}; }
inline Eigen::Vector3d enu_from_ned(const Eigen::Vector3d& v) { return {v.y(), v.x(), -v.z()}; }
inline Eigen::Vector3d frd_from_flu(const Eigen::Vector3d& v) { return {v.x(), -v.y(), -v.z()}; }
inline Eigen::Vector3d flu_from_frd(const Eigen::Vector3d& v) { return {v.x(), -v.y(), -v.z()}; }

inline Eigen::Matrix3d R_NED_ENU() {
  Eigen::Matrix3d R;
  R << 0, 1, 0, 1, 0, 0, 0, 0, -1;
  return R;
}
inline Eigen::Matrix3d R_FLU_FRD() { return Eigen::Vector3d(1, -1, -1).asDiagonal(); }

// The attitude q_WB (ENU ← FLU) as PX4's q (NED ← FRD), and back.
inline Eigen::Quaterniond q_ned_frd_from_enu_flu(const Eigen::Quaterniond& q_WB) {
  return Eigen::Quaterniond(R_NED_ENU() * q_WB.toRotationMatrix() * R_FLU_FRD()).normalized();
}
inline Eigen::Quaterniond q_enu_flu_from_ned_frd(const Eigen::Quaterniond& q_NF) {
  return Eigen::Quaterniond(R_NED_ENU() * q_NF.toRotationMatrix() * R_FLU_FRD()).normalized();
}

}  // namespace swiftlet::drivers::mavlink
