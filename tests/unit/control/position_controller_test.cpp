// SPDX-License-Identifier: Apache-2.0
#include "pipelines/control/position_controller.hpp"

#include <cmath>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

namespace swiftlet::control {
namespace {

// Independent construction of the flat-output attitude: z along a - g, x_B in the plane of z and
// the heading (cos yaw, sin yaw, 0).
Eigen::Matrix3d flat_attitude(const Eigen::Vector3d& a_W, double yaw) {
  const Eigen::Vector3d z = (a_W + Eigen::Vector3d(0, 0, 9.81)).normalized();
  const Eigen::Vector3d x_C(std::cos(yaw), std::sin(yaw), 0.0);
  const Eigen::Vector3d y = z.cross(x_C).normalized();
  Eigen::Matrix3d R;
  R << y.cross(z), y, z;
  return R;
}

struct Circle {
  double radius = 1.5;
  double w = 2.0 / 1.5;  // 2 m/s on r = 1.5 m, as in E.4.3
  double yaw_rate = 0.0;
  msg::ReferenceState at(double t) const {
    msg::ReferenceState r;
    const double c = std::cos(w * t);
    const double s = std::sin(w * t);
    r.p_W = Eigen::Vector3d(radius * c, radius * s, 1.5);
    r.v_W = Eigen::Vector3d(-radius * w * s, radius * w * c, 0.0);
    r.a_W = Eigen::Vector3d(-radius * w * w * c, -radius * w * w * s, 0.0);
    r.j_W = Eigen::Vector3d(radius * w * w * w * s, -radius * w * w * w * c, 0.0);
    r.yaw_rad = yaw_rate * t;
    r.yaw_rate_radps = yaw_rate;
    return r;
  }
};

msg::StateEstimate state_on(const msg::ReferenceState& ref) {
  msg::StateEstimate x;
  x.p_WB = ref.p_W;
  x.v_WB = ref.v_W;
  x.q_WB = Eigen::Quaterniond(flat_attitude(ref.a_W, ref.yaw_rad));
  x.valid = true;
  return x;
}

TEST(PositionController, HoversAtTheReference) {
  msg::ReferenceState ref;
  ref.p_W = Eigen::Vector3d(1.0, -2.0, 1.5);
  ref.yaw_rad = 0.7;
  msg::StateEstimate x;
  x.p_WB = ref.p_W;
  x.q_WB = Eigen::Quaterniond(Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()));
  const msg::RateThrustCommand cmd = position_control(x, ref, {});
  EXPECT_TRUE(cmd.armed);
  EXPECT_NEAR(cmd.c_mps2, 9.81, 1e-12);
  EXPECT_LT(cmd.omega_B_des.norm(), 1e-12);
}

TEST(PositionController, TiltsTowardsALateralError) {
  msg::ReferenceState ref;
  msg::StateEstimate x;
  for (const Eigen::Vector3d& err : {Eigen::Vector3d(0.5, 0, 0), Eigen::Vector3d(0, -0.5, 0),
                                     Eigen::Vector3d(-0.3, 0.4, 0)}) {
    ref.p_W = x.p_WB + err;
    const msg::RateThrustCommand cmd = position_control(x, ref, {});
    // Level vehicle, yaw 0: tilting z_B towards +x needs a positive pitch rate, towards +y a
    // negative roll rate (omega x e_z = (omega_y, -omega_x, 0) is the motion of z_B).
    const Eigen::Vector3d z_motion(cmd.omega_B_des.y(), -cmd.omega_B_des.x(), 0.0);
    EXPECT_GT(z_motion.dot(err), 0.0);
    EXPECT_NEAR(z_motion.normalized().dot(err.normalized()), 1.0, 1e-9);
    // Heading is defined by projecting x_C, not by the minimal tilt: a diagonal tilt leaves a
    // small yaw correction; tilt dominates.
    EXPECT_LT(std::abs(cmd.omega_B_des.z()), 0.1 * cmd.omega_B_des.head<2>().norm());
    EXPECT_NEAR(cmd.c_mps2, 9.81, 1e-9);  // level: the thrust axis is still vertical
  }
}

TEST(PositionController, ClimbsForAVerticalError) {
  msg::ReferenceState ref;
  ref.p_W.z() = 0.5;
  const msg::RateThrustCommand cmd = position_control(msg::StateEstimate{}, ref, {});
  EXPECT_NEAR(cmd.c_mps2, 9.81 + 8.0 * 0.5, 1e-9);
}

TEST(PositionController, LimitsTiltAndRates) {
  PositionControllerParams p;
  msg::ReferenceState ref;
  ref.p_W = Eigen::Vector3d(50.0, 0.0, 0.0);  // absurd error
  const msg::RateThrustCommand cmd = position_control(msg::StateEstimate{}, ref, p);
  EXPECT_LE(cmd.omega_B_des.head<2>().norm(), p.max_rate_radps + 1e-12);
  // Upside down: the demanded thrust on the current axis is negative -> c_min.
  msg::StateEstimate flipped;
  flipped.q_WB = Eigen::Quaterniond(Eigen::AngleAxisd(3.14159265358979323846, Eigen::Vector3d::UnitX()));
  const msg::RateThrustCommand c2 = position_control(flipped, msg::ReferenceState{}, p);
  EXPECT_DOUBLE_EQ(c2.c_mps2, p.c_min_mps2);
  EXPECT_TRUE(c2.omega_B_des.allFinite());
}

TEST(PositionController, JerkFeedForwardMatchesTheCircleAttitudeRate) {
  for (const double yaw_rate : {0.0, 0.8}) {
    Circle circle;
    circle.yaw_rate = yaw_rate;
    for (const double t : {0.0, 0.7, 2.1}) {
      const msg::ReferenceState ref = circle.at(t);
      const msg::RateThrustCommand cmd = position_control(state_on(ref), ref, {});
      // Body rates of the flat attitude by central differences: R^T R_dot = [omega]x.
      const double h = 1e-5;
      const Eigen::Matrix3d R = flat_attitude(ref.a_W, ref.yaw_rad);
      const Eigen::Matrix3d R_dot = (flat_attitude(circle.at(t + h).a_W, circle.at(t + h).yaw_rad) -
                                     flat_attitude(circle.at(t - h).a_W, circle.at(t - h).yaw_rad)) /
                                    (2.0 * h);
      const Eigen::Matrix3d W = R.transpose() * R_dot;
      const Eigen::Vector3d omega(W(2, 1), W(0, 2), W(1, 0));
      EXPECT_LT((cmd.omega_B_des - omega).norm(), 1e-6)
          << "t " << t << " cmd " << cmd.omega_B_des.transpose() << " fd " << omega.transpose();
      // Sign on the counter-clockwise circle: z_B turns with the centripetal acceleration.
      if (t == 0.0 && yaw_rate == 0.0) {
        EXPECT_GT(cmd.omega_B_des.x(), 0.1);
      }
      EXPECT_NEAR(cmd.c_mps2, (ref.a_W + Eigen::Vector3d(0, 0, 9.81)).norm(), 1e-9);
    }
  }
}

}  // namespace
}  // namespace swiftlet::control
