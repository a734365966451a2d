// SPDX-License-Identifier: Apache-2.0
// QuadrotorPlant against independent hand calculations: E.1-E.3 mass properties, free fall,
// balanced hover (thrusts solved from E.12 here), ground rest and take-off, yaw from differential
// drag torque, servo slew, determinism.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>

#include <Eigen/Dense>

#include "core/msg/gravity.hpp"
#include "pipelines/control/morphology_model.hpp"
#include "sim/quadrotor_plant.hpp"

namespace swiftlet::sim {
namespace {

constexpr double kG = kGravity_mps2;
constexpr double kPi = 3.14159265358979323846;

msg::VehicleDescription test_vehicle() {
  msg::VehicleDescription v;
  v.r_body_m = Eigen::Vector3d(0.002, -0.001, 0.003);
  return v;
}

PlantParams air_params(double z = 10.0) {
  PlantParams p;
  p.p0_W = Eigen::Vector3d(0.0, 0.0, z);
  return p;
}

// Direction of arm i in B: the unit vector multiplying b in the rotor formula of E.12.
Eigen::Vector3d arm_dir(int i, double t) {
  switch (i) {
    case 0: return {std::cos(t), std::sin(t), 0};
    case 1: return {std::sin(t), -std::cos(t), 0};
    case 2: return {-std::cos(t), -std::sin(t), 0};
    default: return {-std::sin(t), std::cos(t), 0};
  }
}
Eigen::Vector3d pivot(int i, double l) {
  const double sx[4] = {1, 1, -1, -1}, sy[4] = {1, -1, -1, 1};
  return {sx[i] * l, sy[i] * l, 0};
}
double z_arm(int i, const msg::VehicleDescription& v) {
  return (i % 2 == 0 ? 1.0 : -1.0) * v.rotor_z_offset_m;
}
Eigen::Vector3d rotor_pos(int i, const msg::VehicleDescription& v) {
  const size_t k = static_cast<size_t>(i);
  return pivot(i, v.l_pivot_m) + v.b_arm_m * arm_dir(i, v.theta_rad[k]) +
         Eigen::Vector3d(0, 0, z_arm(i, v));
}

Eigen::Matrix3d skew(const Eigen::Vector3d& r) {
  Eigen::Matrix3d S;
  S << 0, -r.z(), r.y(), r.z(), 0, -r.x(), -r.y(), r.x(), 0;
  return S;
}

struct Part {
  double m;
  Eigen::Vector3d r;
  Eigen::Matrix3d J;  // about its own CoG, in B
};

// E.3.1's parts: body box, arm cuboids rotated about z (E.2), motor and rotor cylinders.
std::vector<Part> parts(const msg::VehicleDescription& v) {
  std::vector<Part> ps;
  const double l = v.l_body_m, h = v.h_body_m;
  ps.push_back({v.m_body_kg, v.r_body_m,
                v.m_body_kg / 12.0 * Eigen::Vector3d(h * h + l * l, h * h + l * l, 2 * l * l)
                                         .asDiagonal()});
  const Eigen::Matrix3d J_arm =
      v.m_arm_kg / 12.0 *
      Eigen::Vector3d(v.w_arm_m * v.w_arm_m + v.h_arm_m * v.h_arm_m,
                      v.h_arm_m * v.h_arm_m + v.b_arm_m * v.b_arm_m,
                      v.w_arm_m * v.w_arm_m + v.b_arm_m * v.b_arm_m)
          .asDiagonal();
  auto cyl = [](double m, double r, double hh) {
    return Eigen::Matrix3d(
        (m / 12.0 * Eigen::Vector3d(3 * r * r + hh * hh, 3 * r * r + hh * hh, 6 * r * r))
            .asDiagonal());
  };
  for (int i = 0; i < 4; ++i) {
    const Eigen::Vector3d d = arm_dir(i, v.theta_rad[static_cast<size_t>(i)]);
    const Eigen::Matrix3d R = Eigen::AngleAxisd(std::atan2(d.y(), d.x()),
                                                Eigen::Vector3d::UnitZ()).toRotationMatrix();
    // The arm in the pivot plane, the rotor at its height, the motor stacked below it.
    const Eigen::Vector3d base = pivot(i, v.l_pivot_m);
    const Eigen::Vector3d rotor = base + v.b_arm_m * d + Eigen::Vector3d(0, 0, z_arm(i, v));
    ps.push_back({v.m_arm_kg, base + 0.5 * v.b_arm_m * d, R * J_arm * R.transpose()});
    ps.push_back({v.m_mot_kg, rotor - Eigen::Vector3d(0, 0, 0.5 * (v.h_rot_m + v.h_mot_m)),
                  cyl(v.m_mot_kg, v.r_mot_m, v.h_mot_m)});
    ps.push_back({v.m_rot_kg, rotor, cyl(v.m_rot_kg, v.r_rot_m, v.h_rot_m)});
  }
  return ps;
}

Eigen::Vector3d cog(const msg::VehicleDescription& v) {  // (E.1)
  double m = 0;
  Eigen::Vector3d s = Eigen::Vector3d::Zero();
  for (const Part& p : parts(v)) {
    m += p.m;
    s += p.m * p.r;
  }
  return s / m;
}

Eigen::Matrix3d inertia(const msg::VehicleDescription& v) {  // (E.3)
  const Eigen::Vector3d c = cog(v);
  Eigen::Matrix3d J = Eigen::Matrix3d::Zero();
  for (const Part& p : parts(v)) {
    const Eigen::Matrix3d S = skew(p.r - c);
    J += p.J - p.m * S * S;
  }
  return J;
}

// Thrusts giving total thrust m g and zero torque about the CoG (E.11 plus drag torques).
std::array<double, 4> hover_thrusts(const msg::VehicleDescription& v) {
  const Eigen::Vector3d c = cog(v);
  Eigen::Matrix4d A;
  for (int i = 0; i < 4; ++i) {
    const Eigen::Vector3d r = rotor_pos(i, v) - c;
    A(0, i) = 1.0;
    A(1, i) = r.y();   // tau_x of f e_z at r
    A(2, i) = -r.x();  // tau_y
    A(3, i) = -v.spin[static_cast<size_t>(i)] * v.k_drag_m;
  }
  const Eigen::Vector4d f = A.lu().solve(Eigen::Vector4d(v.total_mass_kg() * kG, 0, 0, 0));
  return {f(0), f(1), f(2), f(3)};
}

msg::MotorCommand motors(const std::array<double, 4>& f) {
  msg::MotorCommand c;
  c.armed = true;
  c.f_des_N = f;
  return c;
}

double angle_between(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  return a.angularDistance(b);
}

void run(QuadrotorPlant& p, int n) {
  for (int k = 0; k < n; ++k) p.step();
}

TEST(QuadrotorPlant, MassAndInertiaMatchPartModelInX) {
  const msg::VehicleDescription v = test_vehicle();
  QuadrotorPlant plant(v, air_params());
  EXPECT_NEAR(plant.mass_kg(), v.total_mass_kg(), 1e-12);
  EXPECT_LT((plant.com_B() - cog(v)).norm(), 1e-9);
  EXPECT_LT((plant.inertia_about_com_B() - inertia(v)).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(QuadrotorPlant, MassAndInertiaMatchPartModelAsymmetric) {
  msg::VehicleDescription v = test_vehicle();
  v.theta_rad = {0.3, 1.2, -0.4, 2.5};
  QuadrotorPlant plant(v, air_params());
  const Eigen::Matrix3d J = inertia(v);
  EXPECT_GT(std::abs(J(0, 1)), 1e-6);  // the configuration really is asymmetric
  EXPECT_LT((plant.com_B() - cog(v)).norm(), 1e-9);
  EXPECT_LT((plant.inertia_about_com_B() - J).cwiseAbs().maxCoeff(), 1e-9);
}

// The controllers' morphology model (E.1-E.3, pipelines/control/morphology_model) against
// Simbody's own composite mass properties of the plant's multibody, at random arm angles within
// the servo range: the same parts, so the same numbers.
TEST(QuadrotorPlant, MorphologyModelMatchesSimbodyAtRandomArmAngles) {
  msg::VehicleDescription v = test_vehicle();
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(v.theta_min_rad, v.theta_max_rad);
  double worst_cog = 0.0, worst_j = 0.0;
  for (int k = 0; k < 20; ++k) {
    v.theta_rad = {u(rng), u(rng), u(rng), u(rng)};
    QuadrotorPlant plant(v, air_params());
    const control::MorphologyModel m = control::compute_morphology(v, v.theta_rad);
    EXPECT_NEAR(plant.mass_kg(), m.mass_kg, 1e-12);
    worst_cog = std::max(worst_cog, (plant.com_B() - m.r_CoG_B).norm());
    worst_j = std::max(worst_j, (plant.inertia_about_com_B() - m.J_B).norm() / m.J_B.norm());
  }
  RecordProperty("worst_cog_m", std::to_string(worst_cog));
  RecordProperty("worst_inertia_rel", std::to_string(worst_j));
  EXPECT_LT(worst_cog, 1e-9);
  EXPECT_LT(worst_j, 1e-9);
}

TEST(QuadrotorPlant, FreeFallFollowsParabola) {
  msg::VehicleDescription v = test_vehicle();
  v.drag_linear_Nspm.setZero();
  QuadrotorPlant plant(v, air_params(10.0));
  run(plant, 1000);
  const PlantState& s = plant.state();
  EXPECT_EQ(s.t_ns, 1'000'000'000);
  EXPECT_NEAR(s.p_WB.z(), 10.0 - 0.5 * kG, 1e-3);
  EXPECT_NEAR(s.v_WB.z(), -kG, 1e-6);
  EXPECT_LT(s.p_WB.head<2>().norm(), 1e-6);
  EXPECT_LT(s.f_B.norm(), 1e-6);  // free fall: no specific force
  EXPECT_FALSE(s.on_ground);
}

TEST(QuadrotorPlant, BalancedThrustHovers) {
  msg::VehicleDescription v = test_vehicle();
  v.drag_linear_Nspm.setZero();
  QuadrotorPlant plant(v, air_params(10.0));
  const std::array<double, 4> f = hover_thrusts(v);
  EXPECT_GT(std::abs(f[0] - f[2]), 1e-3);  // the CoG offset makes the thrusts unequal
  plant.set_motor_command(motors(f));
  run(plant, 500);  // spin up: 16 motor time constants
  const PlantState s0 = plant.state();
  run(plant, 2000);
  const PlantState& s = plant.state();
  // Thrust balances gravity once spun up, so the velocity lost during spin-up stays constant.
  const Eigen::Vector3d p_expected = s0.p_WB + 2.0 * s0.v_WB;
  EXPECT_LT((s.p_WB - p_expected).norm(), 0.01);
  EXPECT_LT(angle_between(s.q_WB, s0.q_WB), 1.0 * kPi / 180.0);
  EXPECT_LT(angle_between(s0.q_WB, Eigen::Quaterniond::Identity()), 1.0 * kPi / 180.0);
  for (size_t i = 0; i < 4; ++i) {
    EXPECT_NEAR(s.theta_rad[i], kPi / 4, 0.5 * kPi / 180.0);
    EXPECT_NEAR(s.f_rotor_N[i], f[i], 1e-6);
  }
}

TEST(QuadrotorPlant, RestsStillOnGround) {
  const msg::VehicleDescription v = test_vehicle();
  PlantParams p;
  p.p0_W = Eigen::Vector3d(1.0, 2.0, 0.0);
  p.yaw0_rad = 0.5;
  QuadrotorPlant plant(v, p);
  const PlantState s0 = plant.state();
  EXPECT_TRUE(s0.on_ground);
  EXPECT_NEAR(s0.p_WB.x(), 1.0, 1e-3);
  EXPECT_NEAR(s0.p_WB.y(), 2.0, 1e-3);
  const double gear = v.h_body_m / 2 + p.gear_length_m;
  EXPECT_NEAR(s0.p_WB.z(), gear, 1e-3);
  const Eigen::Vector3d x_W = s0.q_WB * Eigen::Vector3d::UnitX();
  EXPECT_NEAR(std::atan2(x_W.y(), x_W.x()), 0.5, 1e-3);
  run(plant, 2000);
  const PlantState& s = plant.state();
  EXPECT_LT((s.p_WB - s0.p_WB).norm(), 1e-3);
  EXPECT_LT(angle_between(s.q_WB, s0.q_WB), 0.1 * kPi / 180.0);
  EXPECT_LT(s.v_WB.norm(), 1e-4);
  EXPECT_LT((s.f_B - Eigen::Vector3d(0, 0, kG)).norm(), 0.02);
  EXPECT_TRUE(s.on_ground);
}

TEST(QuadrotorPlant, TakesOffWithExcessThrust) {
  msg::VehicleDescription v;
  QuadrotorPlant plant(v, PlantParams{});
  const double z0 = plant.state().p_WB.z();
  const double f = 1.2 * v.total_mass_kg() * kG / 4.0;
  plant.set_motor_command(motors({f, f, f, f}));
  run(plant, 1000);
  const PlantState& s = plant.state();
  EXPECT_FALSE(s.on_ground);
  EXPECT_GT(s.p_WB.z() - z0, 0.5);  // ~0.2 g for 1 s, less spin-up and drag
  EXPECT_LT(s.p_WB.z() - z0, 1.0);
  EXPECT_LT(angle_between(s.q_WB, Eigen::Quaterniond::Identity()), 1.0 * kPi / 180.0);
}

TEST(QuadrotorPlant, MotorsOffWhenDisarmed) {
  msg::VehicleDescription v;
  QuadrotorPlant plant(v, PlantParams{});
  msg::MotorCommand c = motors({3.0, 3.0, 3.0, 3.0});
  c.armed = false;
  plant.set_motor_command(c);
  run(plant, 200);
  for (double f : plant.state().f_rotor_N) EXPECT_EQ(f, 0.0);
  plant.set_motor_command(motors({9.0, 9.0, -1.0, 1.0}));
  run(plant, 1000);
  EXPECT_NEAR(plant.state().f_rotor_N[0], v.f_max_N, 1e-6);
  EXPECT_NEAR(plant.state().f_rotor_N[2], v.f_min_N, 1e-6);
}

TEST(QuadrotorPlant, DifferentialThrustYawsClockwiseWhenCcwRotorsSpeedUp) {
  msg::VehicleDescription v;
  v.drag_linear_Nspm.setZero();
  QuadrotorPlant plant(v, air_params(10.0));
  const double f0 = v.total_mass_kg() * kG / 4.0, df = 0.2;
  // Rotors 1, 3 spin counter-clockwise (+1): their reaction torque is -z.
  plant.set_motor_command(motors({f0 + df, f0 - df, f0 + df, f0 - df}));
  const double T = 0.5;
  run(plant, 500);
  const PlantState& s = plant.state();
  const double tau_z = -4.0 * v.k_drag_m * df;
  const double J_zz = plant.inertia_about_com_B()(2, 2);
  const double alpha = v.alpha_s;
  const double w_expected = tau_z / J_zz * (T - alpha * (1.0 - std::exp(-T / alpha)));
  EXPECT_LT(s.omega_B.z(), 0.0);
  EXPECT_NEAR(s.omega_B.z(), w_expected, 0.1 * std::abs(w_expected));
  EXPECT_LT(s.omega_B.head<2>().norm(), 1e-3);
}

TEST(QuadrotorPlant, ArmServoSlewsAtRate) {
  msg::VehicleDescription v;
  QuadrotorPlant plant(v, air_params(10.0));
  msg::ArmCommand a;
  a.theta_rad = v.theta_rad;
  a.theta_rad[0] = 0.0;
  plant.set_arm_command(a);
  const double t_slew = (kPi / 4) / v.servo_rate_radps;
  const int n_half = static_cast<int>(std::lround(0.5 * t_slew / 1e-3));
  run(plant, n_half);
  // Halfway: slew-limited, not a jump.
  EXPECT_NEAR(plant.state().theta_rad[0], kPi / 8, 2.0 * kPi / 180.0);
  run(plant, static_cast<int>(std::lround((t_slew + 0.03) / 1e-3)) - n_half);
  EXPECT_NEAR(plant.state().theta_rad[0], 0.0, 1.0 * kPi / 180.0);
  EXPECT_NEAR(plant.state().theta_rad[1], kPi / 4, 0.5 * kPi / 180.0);
}

TEST(QuadrotorPlant, UnfoldsFromOToXStably) {
  msg::VehicleDescription v;
  v.theta_rad = {kPi, kPi, kPi, kPi};
  QuadrotorPlant plant(v, air_params(10.0));
  msg::ArmCommand a;
  a.theta_rad = {kPi / 4, kPi / 4, kPi / 4, kPi / 4};
  plant.set_arm_command(a);
  run(plant, 1000);  // 3/4 pi at 6 rad/s takes 0.39 s
  for (double t : plant.state().theta_rad) EXPECT_NEAR(t, kPi / 4, 1.0 * kPi / 180.0);
  // Angular momentum stays zero: once the arms stop, so does the body.
  EXPECT_LT(plant.state().omega_B.norm(), 0.01);
}

// E.4.2's overlap losses act at the arms' actual angles: folded to H, the lower propeller of each
// side-by-side pair delivers ~95 % of what it is told, the upper ones all of it; in X nothing is
// lost; and the plant's losses are the morphology model's (the controller's) at those angles.
TEST(QuadrotorPlant, FoldedPropellersLoseThrustToOverlap) {
  msg::VehicleDescription v;
  v.l_pivot_m = 0.054;
  v.b_arm_m = 0.0951;
  v.r_rot_m = 0.0635;
  v.overlap_loss_rotor = 0.73;
  v.overlap_loss_body = 1.0;
  QuadrotorPlant plant(v, air_params(10.0));
  msg::MotorCommand m;
  m.armed = true;
  m.f_des_N = {1.5, 1.5, 1.5, 1.5};
  plant.set_motor_command(m);
  run(plant, 300);
  for (double f : plant.state().f_rotor_N) EXPECT_NEAR(f, 1.5, 1e-3);
  msg::ArmCommand a;
  a.theta_rad = {0.0, kPi / 2, 0.0, kPi / 2};  // H
  plant.set_arm_command(a);
  run(plant, 400);
  const auto& f = plant.state().f_rotor_N;
  EXPECT_NEAR(f[0], 1.5, 1e-3);
  EXPECT_NEAR(f[2], 1.5, 1e-3);
  EXPECT_NEAR(f[1], 0.95 * 1.5, 0.01);
  EXPECT_NEAR(f[3], 0.95 * 1.5, 0.01);
  const auto eta = control::compute_morphology(v, plant.state().theta_rad).thrust_efficiency;
  // (The plant recomputes its losses once an arm has moved 1e-4 rad; the servo still creeps.)
  for (size_t i = 0; i < 4; ++i) EXPECT_NEAR(f[i], eta[i] * 1.5, 5e-4) << i;
}

TEST(QuadrotorPlant, SameInputsGiveBitIdenticalStates) {
  const msg::VehicleDescription v = test_vehicle();
  QuadrotorPlant a(v, PlantParams{}), b(v, PlantParams{});
  const std::array<double, 4> f = hover_thrusts(v);
  for (int k = 0; k < 800; ++k) {
    const double w = 1.0 + 0.3 * std::sin(0.01 * k);
    const msg::MotorCommand c = motors({w * f[0], f[1], w * f[2], f[3]});
    a.set_motor_command(c);
    b.set_motor_command(c);
    a.step();
    b.step();
  }
  const PlantState& sa = a.state();
  const PlantState& sb = b.state();
  EXPECT_EQ(std::memcmp(sa.p_WB.data(), sb.p_WB.data(), sizeof(double) * 3), 0);
  EXPECT_EQ(std::memcmp(sa.q_WB.coeffs().data(), sb.q_WB.coeffs().data(), sizeof(double) * 4), 0);
  EXPECT_EQ(std::memcmp(sa.f_B.data(), sb.f_B.data(), sizeof(double) * 3), 0);
  EXPECT_GT(sa.p_WB.z(), 0.1);  // it did fly
}

}  // namespace
}  // namespace swiftlet::sim
