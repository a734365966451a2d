// SPDX-License-Identifier: Apache-2.0
// A flat-output reference sample as a PAMPC stage reference: position and velocity as given,
// attitude from the thrust direction a − g and the yaw (differential flatness), input reference
// the collective thrust ‖a − g‖ and zero rates.
#pragma once
#include <cmath>

#include <Eigen/Geometry>

#include "core/msg/reference.hpp"
#include "pipelines/control/pampc/pampc_model.hpp"

namespace swiftlet::control::pampc {

inline StageReference stage_reference(const msg::ReferenceState& r, double gravity_mps2) {
  StageReference out;
  const Eigen::Vector3d thrust = r.a_W + Eigen::Vector3d(0.0, 0.0, gravity_mps2);
  const Eigen::Vector3d z_B = thrust.norm() > 1e-6 ? Eigen::Vector3d(thrust.normalized()) : Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d x_C(std::cos(r.yaw_rad), std::sin(r.yaw_rad), 0.0);
  Eigen::Vector3d y_B = z_B.cross(x_C);
  y_B = y_B.norm() > 1e-6 ? Eigen::Vector3d(y_B.normalized()) : Eigen::Vector3d::UnitY();
  Eigen::Matrix3d R;
  R << y_B.cross(z_B), y_B, z_B;
  const Eigen::Quaterniond q(R);
  out.x_ref.segment<3>(0) = r.p_W;
  out.x_ref.segment<4>(3) << q.w(), q.x(), q.y(), q.z();
  out.x_ref.segment<3>(7) = r.v_W;
  out.u_ref << thrust.norm(), 0.0, 0.0, 0.0;
  return out;
}

}  // namespace swiftlet::control::pampc
