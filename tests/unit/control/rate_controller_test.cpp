// SPDX-License-Identifier: Apache-2.0
#include "pipelines/control/rate_controller.hpp"

#include <cmath>
#include <random>

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <gtest/gtest.h>

#include "core/msg/gravity.hpp"
#include "pipelines/control/motor_model.hpp"
#include "test_vehicle.hpp"

namespace swiftlet::control {
namespace {

// Plant of E.4 + E.5, integrated with a 0.1 ms sub-step: J omega_dot = tau - omega x J omega,
// alpha f_dot = f_des - f, tau from the rotor thrusts through the morphology's allocation.
struct Plant {
  Eigen::Matrix3d J;
  Eigen::Matrix4d allocation;
  double alpha_s;
  Eigen::Vector3d omega = Eigen::Vector3d::Zero();
  Eigen::Vector4d f = Eigen::Vector4d::Zero();

  void step(const msg::MotorCommand& cmd, double dt) {
    const Eigen::Vector4d f_des(cmd.f_des_N[0], cmd.f_des_N[1], cmd.f_des_N[2], cmd.f_des_N[3]);
    const int n = 10;
    const double h = dt / n;
    for (int i = 0; i < n; ++i) {
      f += h / alpha_s * (f_des - f);
      const Eigen::Vector3d tau = allocation.bottomRows<3>() * f;
      omega += h * J.inverse() * (tau - omega.cross(J * omega));
    }
  }
};

class RateControllerTest : public ::testing::TestWithParam<std::array<double, 4>> {
 protected:
  void SetUp() override {
    vehicle_ = test::foldable_vehicle();
    vehicle_.theta_rad = GetParam();
    ASSERT_TRUE(rc_.init(vehicle_, {}));
    plant_ = Plant{rc_.morphology().J_B, rc_.morphology().allocation, vehicle_.alpha_s};
    // Start at hover thrust.
    plant_.f = rc_.morphology().allocation.inverse().col(0) * rc_.morphology().mass_kg * kGravity_mps2;
  }
  msg::VehicleDescription vehicle_;
  RateController rc_;
  Plant plant_;
};

TEST_P(RateControllerTest, TracksRateStepsWithoutSaturating) {
  constexpr double kDt = 0.001;
  for (int axis = 0; axis < 3; ++axis) {
    SetUp();
    // Sized for the weakest morphology: roll in H has 4 cm lever arms, and yaw authority comes
    // from rotor drag only (k = 0.016 m).
    const double step = axis == 2 ? 0.3 : 1.0;
    msg::RateThrustCommand cmd;
    cmd.armed = true;
    cmd.c_mps2 = kGravity_mps2;
    for (int k = 0; k < 100; ++k) plant_.step(rc_.step(cmd, plant_.omega, kDt), kDt);  // settle
    cmd.omega_B_des(axis) = step;
    double t_in_band = -1.0;
    bool saturated = false;
    for (int k = 1; k <= 400; ++k) {
      plant_.step(rc_.step(cmd, plant_.omega, kDt), kDt);
      saturated = saturated || rc_.last_allocation().saturated;
      const bool in_band = (plant_.omega - cmd.omega_B_des).norm() <= 0.05 * step;
      if (!in_band) t_in_band = -1.0;
      if (in_band && t_in_band < 0.0) t_in_band = k * kDt;
    }
    EXPECT_FALSE(saturated) << "axis " << axis;
    EXPECT_GT(t_in_band, 0.0) << "axis " << axis;
    EXPECT_LE(t_in_band, 0.15) << "axis " << axis;  // stays within 5 % from then on
  }
}

TEST_P(RateControllerTest, HoldsHoverWithThrustsSummingToWeight) {
  msg::RateThrustCommand cmd;
  cmd.armed = true;
  cmd.c_mps2 = kGravity_mps2;
  msg::MotorCommand out;
  for (int k = 0; k < 1000; ++k) {
    out = rc_.step(cmd, plant_.omega, 0.001);
    plant_.step(out, 0.001);
  }
  ASSERT_TRUE(out.armed);
  double sum = 0.0;
  for (double f : out.f_des_N) sum += f;
  EXPECT_NEAR(sum, rc_.morphology().mass_kg * 9.81, 1e-6);
  EXPECT_LT(plant_.omega.norm(), 1e-6);
  EXPECT_FALSE(rc_.last_allocation().saturated);
  // Zero torque about the CoG from the commanded thrusts (the asymmetric cases need unequal ones).
  const Eigen::Vector4d f(out.f_des_N[0], out.f_des_N[1], out.f_des_N[2], out.f_des_N[3]);
  EXPECT_LT((rc_.morphology().allocation.bottomRows<3>() * f).norm(), 1e-6);
}

TEST_P(RateControllerTest, RejectsAnInitialRateDisturbance) {
  plant_.omega = Eigen::Vector3d(3.0, -2.0, 0.5);
  msg::RateThrustCommand cmd;
  cmd.armed = true;
  cmd.c_mps2 = kGravity_mps2;
  for (int k = 0; k < 500; ++k) plant_.step(rc_.step(cmd, plant_.omega, 0.001), 0.001);
  EXPECT_LT(plant_.omega.norm(), 0.05);
}

INSTANTIATE_TEST_SUITE_P(Morphologies, RateControllerTest,
                         ::testing::Values(test::kThetaX, test::kThetaH, test::kThetaT,
                                           std::array<double, 4>{0.5, 1.2, 0.9, 0.3}));

TEST(RateController, DisarmedGivesZeroAndResetsTheMotorEstimate) {
  RateController rc;
  ASSERT_TRUE(rc.init(test::foldable_vehicle(), {}));
  msg::RateThrustCommand cmd;
  cmd.armed = true;
  cmd.c_mps2 = kGravity_mps2;
  for (int k = 0; k < 50; ++k) rc.step(cmd, Eigen::Vector3d::Zero(), 0.001);
  cmd.omega_B_des = Eigen::Vector3d(1.0, 0.0, 0.0);
  rc.step(cmd, Eigen::Vector3d::Zero(), 0.001);
  rc.step(cmd, Eigen::Vector3d::Zero(), 0.001);  // tau_hat lags the command by one tick
  EXPECT_GT(rc.tau_hat().x(), 0.0);
  cmd.armed = false;
  const msg::MotorCommand out = rc.step(cmd, Eigen::Vector3d::Zero(), 0.001);
  EXPECT_FALSE(out.armed);
  for (double f : out.f_des_N) EXPECT_EQ(f, 0.0);
  EXPECT_EQ(rc.tau_hat(), Eigen::Vector3d::Zero());
}

TEST(RateController, PassesTheHeaderThrough) {
  RateController rc;
  ASSERT_TRUE(rc.init(test::foldable_vehicle(), {}));
  msg::RateThrustCommand cmd;
  cmd.armed = true;
  cmd.header.trace_id = 77;
  cmd.header.stamp_ns = 123;
  const msg::MotorCommand out = rc.step(cmd, Eigen::Vector3d::Zero(), 0.001);
  EXPECT_EQ(out.header.trace_id, 77u);
  EXPECT_EQ(out.header.stamp_ns, 123);
}

TEST(RateController, ArmAnglesUpdateModelAndGains) {
  RateController rc;
  ASSERT_TRUE(rc.init(test::foldable_vehicle(), {}));
  const Eigen::Matrix<double, 3, 6> K_x = rc.gain();
  const double J_xx = rc.morphology().J_B(0, 0);
  ASSERT_TRUE(rc.set_arm_angles(test::kThetaH));
  EXPECT_EQ(rc.arm_angles(), test::kThetaH);
  EXPECT_LT(rc.morphology().J_B(0, 0), J_xx);
  EXPECT_GT((rc.gain() - K_x).norm(), 1e-6);
  EXPECT_EQ(rc.lqr().last_solve().sign_iterations, 0);  // warm-started
  // Gains equal a cold solve for the same inertia.
  RateLqr cold;
  ASSERT_TRUE(cold.init(rc.morphology().J_B, 0.03, {}));
  EXPECT_LT((cold.gain() - rc.gain()).norm(), 1e-8 * cold.gain().norm());
}

TEST(RateController, RejectsASingularMorphologyAndKeepsTheOldOne) {
  RateController rc;
  ASSERT_TRUE(rc.init(test::foldable_vehicle(), {}));
  const Eigen::Matrix<double, 3, 6> K = rc.gain();
  // All four rotors on the body y axis (x = l + b cos t = 0 etc.): no pitch authority.
  const double c = std::acos(-0.04 / 0.115);
  const double s = std::asin(-0.04 / 0.115);
  EXPECT_FALSE(rc.set_arm_angles({c, s, c, s}));
  EXPECT_EQ(rc.arm_angles(), test::kThetaX);
  EXPECT_EQ(rc.gain(), K);
}

TEST(RateLqr, FeedbackSignsPushTowardsTheReference) {
  RateLqr lqr;
  const Eigen::Matrix3d J = Eigen::Vector3d(0.002, 0.0025, 0.004).asDiagonal();
  ASSERT_TRUE(lqr.init(J, 0.03, {}));
  const Eigen::Vector3d zero = Eigen::Vector3d::Zero();
  for (int axis = 0; axis < 3; ++axis) {
    Eigen::Vector3d w_des = Eigen::Vector3d::Zero();
    w_des(axis) = 1.0;
    // Rate below the reference: torque about that axis must be positive.
    const Eigen::Vector3d tau = lqr.torque_command(w_des, zero, zero, zero);
    EXPECT_GT(tau(axis), 0.0);
    // Torque already above the reference torque (0 here): command is reduced.
    Eigen::Vector3d tau_hat = Eigen::Vector3d::Zero();
    tau_hat(axis) = 0.05;
    EXPECT_LT(lqr.torque_command(zero, zero, zero, tau_hat)(axis), 0.0);
  }
  // On the reference, the command is exactly the reference torque (feed-forward terms of E.9).
  const Eigen::Vector3d w(0.7, -1.1, 0.4);
  const Eigen::Vector3d w_dot(2.0, 1.0, -3.0);
  const Eigen::Vector3d tau_ref = w.cross(J * w) + J * w_dot;
  EXPECT_LT((lqr.torque_command(w, w_dot, w, tau_ref) - tau_ref).norm(), 1e-15);
}

TEST(MotorModel, ExactFirstOrderDiscretization) {
  MotorModel m(0.03);
  const Eigen::Vector4d f_des(1.0, 2.0, 0.5, 4.0);
  for (int k = 0; k < 30; ++k) m.step(f_des, 0.001);
  const Eigen::Vector4d expected = f_des * (1.0 - std::exp(-0.03 / 0.03));
  EXPECT_LT((m.thrust_N() - expected).norm(), 1e-12);
  m.step(f_des, -1.0);  // ignored
  m.step(f_des, std::nan(""));
  EXPECT_LT((m.thrust_N() - expected).norm(), 1e-12);
}

}  // namespace
}  // namespace swiftlet::control
