// SPDX-License-Identifier: Apache-2.0
// Position controller (100 Hz) + rate controller (1 kHz) on a rigid-body plant: checks that the
// sign and frame conventions of the two loops agree, and that the drag feed-forward removes the
// lag behind a moving reference.
#include <cmath>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "core/msg/gravity.hpp"
#include "pipelines/control/position_controller.hpp"
#include "pipelines/control/rate_controller.hpp"
#include "test_vehicle.hpp"

namespace swiftlet::control {
namespace {

struct RigidBody {
  double mass;
  Eigen::Matrix3d J;
  Eigen::Matrix4d allocation;
  double alpha_s;
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  Eigen::Vector3d v = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  Eigen::Vector3d omega = Eigen::Vector3d::Zero();
  Eigen::Vector4d f = Eigen::Vector4d::Zero();
  Eigen::Vector3d drag_Nspm = Eigen::Vector3d::Zero();  // linear drag per body axis

  void step(const msg::MotorCommand& cmd, double dt) {
    const Eigen::Vector4d f_des(cmd.f_des_N[0], cmd.f_des_N[1], cmd.f_des_N[2], cmd.f_des_N[3]);
    const int n = 4;
    const double h = dt / n;
    for (int i = 0; i < n; ++i) {
      f += h / alpha_s * (f_des - f);
      const Eigen::Vector4d w = allocation * f;
      const Eigen::Vector3d f_drag_B = -drag_Nspm.cwiseProduct(q.inverse() * v);
      const Eigen::Vector3d a = q * (Eigen::Vector3d(0, 0, w(0)) + f_drag_B) / mass + gravity_W();
      p += h * v;
      v += h * a;
      omega += h * J.inverse() * (w.tail<3>() - omega.cross(J * omega));
      const Eigen::Vector3d dtheta = omega * h;
      if (dtheta.norm() > 0.0) {
        q = (q * Eigen::Quaterniond(Eigen::AngleAxisd(dtheta.norm(), dtheta.normalized())))
                .normalized();
      }
    }
  }
};

TEST(ClosedLoop, RecoversFromPositionAndYawErrorsInEveryMorphology) {
  for (const auto& theta : {test::kThetaX, test::kThetaH, test::kThetaT}) {
    msg::VehicleDescription v = test::foldable_vehicle();
    v.theta_rad = theta;
    RateController rc;
    ASSERT_TRUE(rc.init(v, {}));
    RigidBody body{rc.morphology().mass_kg, rc.morphology().J_B, rc.morphology().allocation,
                   v.alpha_s};
    body.f = rc.morphology().allocation.inverse().col(0) * body.mass * kGravity_mps2;
    body.p = Eigen::Vector3d(0.5, -0.4, -0.3);
    body.q = Eigen::Quaterniond(Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitZ()));
    msg::ReferenceState ref;
    ref.yaw_rad = 0.0;
    msg::RateThrustCommand cmd;
    for (int k = 0; k < 5000; ++k) {
      if (k % 10 == 0) {
        msg::StateEstimate x;
        x.p_WB = body.p;
        x.v_WB = body.v;
        x.q_WB = body.q;
        x.omega_B = body.omega;
        cmd = position_control(x, ref, {});
      }
      body.step(rc.step(cmd, body.omega, 0.001), 0.001);
    }
    EXPECT_LT(body.p.norm(), 0.02);
    const Eigen::Vector3d x_B = body.q * Eigen::Vector3d::UnitX();
    EXPECT_LT(std::abs(std::atan2(x_B.y(), x_B.x())), 0.02);
    EXPECT_LT(body.omega.norm(), 0.02);
  }
}

// Following a reference at 4 m/s through linear drag: without the feed-forward the vehicle
// settles D v / k_p behind it; with it, on it.
double lag_behind_moving_reference(bool drag_feedforward) {
  const msg::VehicleDescription v = test::foldable_vehicle();
  RateController rc;
  EXPECT_TRUE(rc.init(v, {}));
  RigidBody body{rc.morphology().mass_kg, rc.morphology().J_B, rc.morphology().allocation, v.alpha_s};
  body.f = rc.morphology().allocation.inverse().col(0) * body.mass * kGravity_mps2;
  body.drag_Nspm = Eigen::Vector3d(0.2, 0.2, 0.3);
  PositionControllerParams params;
  params.drag_feedforward = drag_feedforward;
  params.drag_per_mass_B = body.drag_Nspm / body.mass;
  const double speed = 4.0;
  body.v = Eigen::Vector3d(speed, 0.0, 0.0);
  msg::RateThrustCommand cmd;
  msg::ReferenceState ref;
  for (int k = 0; k < 6000; ++k) {
    const double t = k * 0.001;
    if (k % 10 == 0) {
      ref.p_W = Eigen::Vector3d(speed * t, 0.0, 0.0);
      ref.v_W = Eigen::Vector3d(speed, 0.0, 0.0);
      msg::StateEstimate x;
      x.p_WB = body.p;
      x.v_WB = body.v;
      x.q_WB = body.q;
      x.omega_B = body.omega;
      cmd = position_control(x, ref, params);
    }
    body.step(rc.step(cmd, body.omega, 0.001), 0.001);
  }
  return (Eigen::Vector3d(speed * 6.0, 0.0, 0.0) - body.p).norm();  // the reference where the body is now
}

TEST(ClosedLoop, DragFeedForwardRemovesTheLagBehindAMovingReference) {
  const double without = lag_behind_moving_reference(false), with = lag_behind_moving_reference(true);
  RecordProperty("lag_without_m", std::to_string(without));
  RecordProperty("lag_with_m", std::to_string(with));
  EXPECT_GT(without, 0.05);  // D v / k_p
  EXPECT_LT(with, 0.01);
}

}  // namespace
}  // namespace swiftlet::control
