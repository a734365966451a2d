// SPDX-License-Identifier: Apache-2.0
// Simbody model of the foldable quadrotor; see quadrotor_plant.hpp. Equations: part model E.1-E.3
// (as Simbody bodies, Simbody composes them), rotor geometry E.12, motor dynamics E.5. Free bodies
// (thrown objects) are extra mobilized bodies on free joints with a gravity-cancelling force while
// held.
#include "sim/quadrotor_plant.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

// Simbody 3.7's index types compare through an implicit int conversion, which C++20's reversed
// operator candidates make ambiguous (GCC rejects <Simbody.h> under -std=c++20). An exact-match
// comparison declared before the headers resolves every such use to the same int comparison.
namespace SimTK {
template <class T>
  requires requires(const T& t) {
    t.isValidExtended();
    static_cast<int>(t);
  }
bool operator==(const T& a, const T& b) {
  return static_cast<int>(a) == static_cast<int>(b);
}
}  // namespace SimTK

// Simbody 3.7's MultibodyGraphMaker.h (which this file does not use) declares std::vector members
// of types it has only forward-declared; C++20's constexpr std::vector makes that ill-formed and
// clang rejects it (simbody/simbody#766, fixed after 3.7). Its include guard keeps it out.
#define SimTK_SIMMATH_MULTIBODY_GRAPH_MAKER_H_

// Debian's libsimbody is built without NDEBUG, and some Simbody classes (CacheEntryInfo) have
// members only when NDEBUG is unset: the headers must see the library's setting or the layouts
// disagree and realizeTopology() crashes. Assertions in the rest of this file stay as configured.
#ifdef NDEBUG
#undef NDEBUG
#include <Simbody.h>
#define NDEBUG
#include <cassert>
#else
#include <Simbody.h>
#endif

#include "core/msg/gravity.hpp"
#include "core/msg/time.hpp"
#include "pipelines/control/morphology_model.hpp"

namespace swiftlet::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;
// Arm i's pivot signs and the direction of its theta = 0 in B, so that the pin angle is theta_i
// and the arm's x axis reproduces the rotor positions of E.12 (see core/msg/vehicle.hpp).
constexpr std::array<double, 4> kPivotSx{1.0, 1.0, -1.0, -1.0};
constexpr std::array<double, 4> kPivotSy{1.0, -1.0, -1.0, 1.0};
constexpr std::array<double, 4> kArmPhi{0.0, -kPi / 2.0, kPi, kPi / 2.0};
// Rotors 1 and 3 sit above, 2 and 4 below the pivot plane so folded props clear (E.2).
constexpr std::array<double, 4> kRotorZSign{1.0, -1.0, 1.0, -1.0};
constexpr double kRetuneAngle_rad = 0.05;

Eigen::Vector3d to_eigen(const SimTK::Vec3& v) { return {v[0], v[1], v[2]}; }
SimTK::Vec3 to_simtk(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

// What the force element reads; written by the plant only between integration steps.
struct Actuation {
  std::array<double, 4> f_N{};
  std::array<double, 4> eta{1.0, 1.0, 1.0, 1.0};  // thrust kept after overlap losses (E.4.2)
  std::array<double, 4> theta_ref_rad{};
  std::array<double, 4> theta_ref_rate_radps{};
  std::array<double, 4> theta_err_int_rad_s{};
};

struct Geometry {
  std::array<SimTK::Vec3, 4> p_rotor_A;   // rotor centre in arm frame A
  std::array<SimTK::Vec3, 4> axis_A;      // thrust direction in A (body z unless tilted)
  std::array<double, 4> spin{};
  std::array<double, 4> servo_kp{};       // J_pin omega_n^2
  std::array<double, 4> servo_kd{};       // 2 J_pin omega_n
  std::array<double, 4> servo_ki{};       // J_pin omega_n^3 / 5
  std::array<SimTK::Vec3, 4> p_gear_B;
  SimTK::Vec3 drag_Nspm;
  double k_drag_m = 0.0;
  double ground_k = 0.0, ground_c = 0.0, ground_mu = 0.0, v_slip = 1.0;
};

// All non-gravity forces in one element: one pass, no per-force bookkeeping in Simbody.
class PlantForces : public SimTK::Force::Custom::Implementation {
 public:
  PlantForces(const SimTK::MobilizedBody& body, const std::array<SimTK::MobilizedBody, 4>& arms,
              const Geometry& geo, const Actuation& act)
      : body_(body), arms_(arms), geo_(geo), act_(act) {}

  void calcForce(const SimTK::State& s, SimTK::Vector_<SimTK::SpatialVec>& body_forces,
                 SimTK::Vector_<SimTK::Vec3>&, SimTK::Vector& mobility_forces) const override {
    for (int i = 0; i < 4; ++i) {
      const SimTK::MobilizedBody& arm = arms_[static_cast<size_t>(i)];
      const size_t k = static_cast<size_t>(i);
      const SimTK::Rotation& R_WA = arm.getBodyRotation(s);
      const SimTK::Vec3 axis_W = R_WA * geo_.axis_A[k];
      arm.applyForceToBodyPoint(s, geo_.p_rotor_A[k], act_.eta[k] * act_.f_N[k] * axis_W, body_forces);
      // Reaction of the rotor drag on the arm, about the rotor axis.
      arm.applyBodyTorque(s, (-geo_.spin[k] * geo_.k_drag_m * act_.f_N[k]) * axis_W, body_forces);
      const double q = arm.getOneQ(s, 0);
      const double u = arm.getOneU(s, 0);
      const double tau = geo_.servo_kp[k] * (act_.theta_ref_rad[k] - q) +
                         geo_.servo_kd[k] * (act_.theta_ref_rate_radps[k] - u) +
                         geo_.servo_ki[k] * act_.theta_err_int_rad_s[k];
      arm.applyOneMobilityForce(s, 0, tau, mobility_forces);
    }

    const SimTK::Transform& X_WB = body_.getBodyTransform(s);
    const SimTK::Vec3& v_W = body_.getBodyOriginVelocity(s);
    const SimTK::Vec3 v_B = ~X_WB.R() * v_W;
    const SimTK::Vec3 f_drag_B(-geo_.drag_Nspm[0] * v_B[0], -geo_.drag_Nspm[1] * v_B[1],
                               -geo_.drag_Nspm[2] * v_B[2]);
    body_.applyForceToBodyPoint(s, SimTK::Vec3(0.0), X_WB.R() * f_drag_B, body_forces);

    for (const SimTK::Vec3& p_B : geo_.p_gear_B) {
      const SimTK::Vec3 p_W = X_WB * p_B;
      if (p_W[2] >= 0.0) continue;
      const SimTK::Vec3 v_p_W = body_.findStationVelocityInGround(s, p_B);
      // Normal force only while penetrating and never pulling (damping cannot make it adhesive).
      const double f_n = std::max(0.0, -geo_.ground_k * p_W[2] - geo_.ground_c * v_p_W[2]);
      // Coulomb friction, viscous below v_slip so the explicit step stays stable and a vehicle
      // at rest feels no tangential force at all.
      const double v_t = std::sqrt(v_p_W[0] * v_p_W[0] + v_p_W[1] * v_p_W[1]);
      const double gain = geo_.ground_mu * f_n / std::max(v_t, geo_.v_slip);
      const SimTK::Vec3 f_W(-gain * v_p_W[0], -gain * v_p_W[1], f_n);
      body_.applyForceToBodyPoint(s, p_B, f_W, body_forces);
    }
  }

  SimTK::Real calcPotentialEnergy(const SimTK::State&) const override { return 0.0; }

 private:
  SimTK::MobilizedBody body_;
  std::array<SimTK::MobilizedBody, 4> arms_;
  const Geometry& geo_;
  const Actuation& act_;
};

// Holds parked free bodies: exactly the opposite of UniformGravity on each held one.
class HoldForces : public SimTK::Force::Custom::Implementation {
 public:
  HoldForces(const std::vector<SimTK::MobilizedBody::Free>& bodies, const std::vector<FreeBodySpec>& specs,
             const std::vector<uint8_t>& held)
      : bodies_(bodies), specs_(specs), held_(held) {}
  void calcForce(const SimTK::State& s, SimTK::Vector_<SimTK::SpatialVec>& body_forces, SimTK::Vector_<SimTK::Vec3>&,
                 SimTK::Vector&) const override {
    for (size_t i = 0; i < bodies_.size(); ++i) {
      if (held_[i] == 0) continue;
      bodies_[i].applyForceToBodyPoint(s, SimTK::Vec3(0.0), SimTK::Vec3(0.0, 0.0, specs_[i].mass_kg * kGravity_mps2),
                                       body_forces);
    }
  }
  SimTK::Real calcPotentialEnergy(const SimTK::State&) const override { return 0.0; }

 private:
  const std::vector<SimTK::MobilizedBody::Free>& bodies_;
  const std::vector<FreeBodySpec>& specs_;
  const std::vector<uint8_t>& held_;
};

}  // namespace

struct QuadrotorPlant::Impl {
  msg::VehicleDescription vehicle;
  PlantParams params;
  Geometry geo;
  Actuation act;
  std::array<double, 4> theta_cmd_rad{};
  msg::MotorCommand motor_cmd;
  double motor_beta = 0.0;  // 1 - exp(-dt / alpha), exact discretization of (E.5)
  int64_t step_ns = 0;
  int64_t n_steps = 0;
  double gear_height_m = 0.0;
  std::array<double, 4> theta_tuned_rad{};  // arm angles at the last servo tuning
  std::array<double, 4> theta_eta_rad{};    // arm angles of act.eta

  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter{system};
  SimTK::GeneralForceSubsystem forces{system};
  SimTK::MobilizedBody::Free body;
  std::array<SimTK::MobilizedBody::Pin, 4> arms;
  SimTK::State s;
  SimTK::Vector y0, ydot0;
  PlantState out;
  std::vector<FreeBodySpec> free_specs;
  std::vector<SimTK::MobilizedBody::Free> free_bodies;
  std::vector<uint8_t> held;  // per free body

  Impl(const msg::VehicleDescription& v, const PlantParams& p, const std::vector<FreeBodySpec>& free);
  void build();
  void init_state();
  void tune_servos();
  void heun_step();
  void update_actuators();
  void update_overlap(bool force);
  void fill_output();
};

QuadrotorPlant::Impl::Impl(const msg::VehicleDescription& v, const PlantParams& p, const std::vector<FreeBodySpec>& free)
    : vehicle(v), params(p), free_specs(free), held(free.size(), 1) {
  for (const FreeBodySpec& b : free) {
    if (!(b.mass_kg > 0.0) || !(b.inertia_kgm2.minCoeff() > 0.0)) {
      throw std::invalid_argument("QuadrotorPlant: free bodies need positive mass and inertia");
    }
  }
  if (v.m_arm_kg + v.m_mot_kg + v.m_rot_kg <= 0.0 || v.m_body_kg <= 0.0) {
    throw std::invalid_argument("QuadrotorPlant: central body and arms need positive mass");
  }
  if (!(p.step_s > 0.0)) throw std::invalid_argument("QuadrotorPlant: step_s must be > 0");
  step_ns = s_to_ns(p.step_s);
  motor_beta = 1.0 - std::exp(-p.step_s / v.alpha_s);
  build();
  init_state();
}

void QuadrotorPlant::Impl::build() {
  using SimTK::Inertia;
  using SimTK::UnitInertia;
  using SimTK::Vec3;
  const auto& v = vehicle;

  // Central body: box about its own CoG r_body, referred to B's origin (E.3, first term).
  const Vec3 r_body = to_simtk(v.r_body_m);
  const Inertia I_body_com =
      v.m_body_kg * UnitInertia::brick(v.l_body_m / 2, v.l_body_m / 2, v.h_body_m / 2);
  const SimTK::MassProperties mp_body(v.m_body_kg, r_body,
                                      I_body_com.shiftFromMassCenter(-r_body, v.m_body_kg));
  body = SimTK::MobilizedBody::Free(matter.Ground(), SimTK::Transform(),
                                    SimTK::Body::Rigid(mp_body), SimTK::Transform());

  for (size_t i = 0; i < 4; ++i) {
    // Arm frame A: origin at the pivot, x along the arm, z = body z. As the controllers'
    // morphology model places the parts (pipelines/control/morphology_model.hpp, E.3.1): the arm
    // cuboid centred at b/2 in the pivot plane, the rotor at the tip at its height z_i, the motor
    // stacked directly below it.
    const double z_i = kRotorZSign[i] * v.rotor_z_offset_m;
    const Vec3 c_arm(v.b_arm_m / 2, 0, 0);
    const Vec3 c_tip(v.b_arm_m, 0, z_i);
    const Vec3 c_mot(v.b_arm_m, 0, z_i - 0.5 * (v.h_rot_m + v.h_mot_m));
    const Inertia I_arm =
        v.m_arm_kg * UnitInertia::brick(v.b_arm_m / 2, v.w_arm_m / 2, v.h_arm_m / 2);
    const Inertia I_mot = v.m_mot_kg * UnitInertia::cylinderAlongZ(v.r_mot_m, v.h_mot_m / 2);
    const Inertia I_rot = v.m_rot_kg * UnitInertia::cylinderAlongZ(v.r_rot_m, v.h_rot_m / 2);
    const double m = v.m_arm_kg + v.m_mot_kg + v.m_rot_kg;
    const Vec3 com = (v.m_arm_kg * c_arm + v.m_mot_kg * c_mot + v.m_rot_kg * c_tip) / m;
    const Inertia I_A = I_arm.shiftFromMassCenter(-c_arm, v.m_arm_kg) +
                        I_mot.shiftFromMassCenter(-c_mot, v.m_mot_kg) +
                        I_rot.shiftFromMassCenter(-c_tip, v.m_rot_kg);
    const SimTK::Transform X_BF(SimTK::Rotation(kArmPhi[i], SimTK::ZAxis),
                                Vec3(kPivotSx[i] * v.l_pivot_m, kPivotSy[i] * v.l_pivot_m, 0));
    arms[i] = SimTK::MobilizedBody::Pin(body, X_BF, SimTK::Body::Rigid(
                                            SimTK::MassProperties(m, com, I_A)),
                                        SimTK::Transform());

    geo.p_rotor_A[i] = c_tip;
    // Tilt about the arm's (outward) x axis.
    // Tilt sense follows the spin so the tilt adds to each rotor's own drag torque (A.4.1: more
    // yaw authority) and cancels at equal thrusts.
    geo.axis_A[i] = Vec3(0, -v.spin[static_cast<size_t>(i)] * std::sin(v.motor_tilt_rad), std::cos(v.motor_tilt_rad));
    geo.spin[i] = v.spin[i];
  }
  const double zg = -v.h_body_m / 2 - params.gear_length_m;
  const double hl = v.l_body_m / 2;
  geo.p_gear_B = {Vec3(hl, hl, zg), Vec3(hl, -hl, zg), Vec3(-hl, -hl, zg), Vec3(-hl, hl, zg)};
  gear_height_m = -zg;
  geo.drag_Nspm = to_simtk(v.drag_linear_Nspm);
  geo.k_drag_m = v.k_drag_m;
  geo.ground_k = params.ground_k_Npm;
  geo.ground_c = params.ground_c_Nspm;
  geo.ground_mu = params.ground_mu;
  geo.v_slip = params.ground_v_slip_mps;

  SimTK::Force::UniformGravity(forces, matter, Vec3(0, 0, -kGravity_mps2));
  std::array<SimTK::MobilizedBody, 4> arm_handles{arms[0], arms[1], arms[2], arms[3]};
  SimTK::Force::Custom(forces, new PlantForces(body, arm_handles, geo, act));
  // After the vehicle's bodies, so its coordinates keep their places in the state.
  for (const FreeBodySpec& b : free_specs) {
    const SimTK::MassProperties mp(b.mass_kg, Vec3(0), Inertia(b.inertia_kgm2.x(), b.inertia_kgm2.y(), b.inertia_kgm2.z()));
    free_bodies.emplace_back(matter.Ground(), SimTK::Transform(), SimTK::Body::Rigid(mp), SimTK::Transform());
  }
  if (!free_bodies.empty()) SimTK::Force::Custom(forces, new HoldForces(free_bodies, free_specs, held));
  system.realizeTopology();
}

void QuadrotorPlant::Impl::init_state() {
  s = system.getDefaultState();
  for (size_t i = 0; i < 4; ++i) {
    arms[i].setOneQ(s, 0, vehicle.theta_rad[i]);
    act.theta_ref_rad[i] = vehicle.theta_rad[i];
    theta_cmd_rad[i] = vehicle.theta_rad[i];
  }
  system.realize(s, SimTK::Stage::Position);
  tune_servos();
  update_overlap(true);
  const double m = matter.calcSystemMass(s);
  // Resting height: gear length plus the static spring deflection.
  const double z_rest = gear_height_m + m * kGravity_mps2 / (4.0 * params.ground_k_Npm);
  const bool on_ground = params.p0_W.z() <= z_rest;
  const Eigen::Vector3d p0(params.p0_W.x(), params.p0_W.y(),
                           on_ground ? z_rest : params.p0_W.z());
  body.setQToFitTransform(
      s, SimTK::Transform(SimTK::Rotation(params.yaw0_rad, SimTK::ZAxis), to_simtk(p0)));
  y0.resize(s.getNY());
  ydot0.resize(s.getNY());
  system.realize(s, SimTK::Stage::Acceleration);
  if (on_ground) {
    // Let an off-centre CoG settle into its static tilt, so a landed vehicle starts at rest.
    for (int k = 0; k < 500; ++k) {
      heun_step();
      system.realize(s, SimTK::Stage::Acceleration);
    }
    s.updU() = 0.0;
    s.setTime(0.0);
    system.realize(s, SimTK::Stage::Acceleration);
  }
  fill_output();
}

// Critically damped PD at servo_omega_n plus a slow integral (pole near -omega_n/5): a position
// servo holds its angle under the rotor's drag torque, and without it the droop (~0.2 deg) moves
// the rotors unevenly whenever thrusts differ, tilting a balanced hover. The gains use the arm's
// inertia about its pin as the pin feels it in flight, 1 / (M^-1)_ii: the body turns back when an
// arm swings, so this is ~2.5x smaller than the arm's inertia about the pivot. Tuning on the
// latter puts the arms' common mode (all four against the body, another ~2.7x lighter) beyond the
// explicit step's stability limit at 1 kHz. Both inertias change with the arm angles, so the
// gains are retuned whenever an arm has moved by kRetuneAngle_rad (unfolding O -> X with gains
// of O goes unstable otherwise).
void QuadrotorPlant::Impl::tune_servos() {
  SimTK::Matrix M;
  matter.calcM(s, M);
  const SimTK::Matrix M_inv = M.invert();
  const double w = vehicle.servo_omega_n;
  for (size_t i = 0; i < 4; ++i) {
    const int k = arms[i].getFirstUIndex(s);
    const double J_pin = 1.0 / M_inv(k, k);
    geo.servo_kp[i] = J_pin * w * w;
    geo.servo_kd[i] = 2.0 * J_pin * w;
    geo.servo_ki[i] = J_pin * w * w * w / 5.0;
    theta_tuned_rad[i] = arms[i].getOneQ(s, 0);
  }
}

// Heun's method (explicit RK2): exact for constant accelerations, two force evaluations per step.
// The derivative at the start is already realized (end of the previous step).
void QuadrotorPlant::Impl::heun_step() {
  const double dt = params.step_s;
  const double t0 = s.getTime();
  y0 = s.getY();
  ydot0 = s.getYDot();
  {
    SimTK::Vector& y = s.updY();
    for (int k = 0; k < y.size(); ++k) y[k] = y0[k] + dt * ydot0[k];
  }
  s.setTime(t0 + dt);
  system.realize(s, SimTK::Stage::Acceleration);
  const SimTK::Vector& ydot1 = s.getYDot();
  // ydot1 lives in the cache which updY() invalidates, so combine into y0 first.
  for (int k = 0; k < y0.size(); ++k) y0[k] += 0.5 * dt * (ydot0[k] + ydot1[k]);
  s.updY() = y0;
  matter.normalizeQuaternions(s);
}

void QuadrotorPlant::Impl::update_actuators() {
  for (size_t i = 0; i < 4; ++i) {
    const double f_des = motor_cmd.armed
                             ? std::clamp(motor_cmd.f_des_N[i], vehicle.f_min_N, vehicle.f_max_N)
                             : 0.0;
    act.f_N[i] = motor_cmd.armed ? act.f_N[i] + motor_beta * (f_des - act.f_N[i]) : 0.0;
    const double max_step = vehicle.servo_rate_radps * params.step_s;
    const double d = std::clamp(theta_cmd_rad[i] - act.theta_ref_rad[i], -max_step, max_step);
    act.theta_ref_rad[i] += d;
    act.theta_ref_rate_radps[i] = d / params.step_s;
    act.theta_err_int_rad_s[i] += (act.theta_ref_rad[i] - arms[i].getOneQ(s, 0)) * params.step_s;
  }
  update_overlap(false);
  // Simbody cannot see the actuation change: drop the cached forces.
  s.invalidateAllCacheAtOrAbove(SimTK::Stage::Dynamics);
}

// The overlap losses follow the arms as they are (not as commanded); recomputed once an arm has
// moved by 1e-4 rad (the loss changes by < 1e-4 of the thrust in between).
void QuadrotorPlant::Impl::update_overlap(bool force) {
  std::array<double, 4> theta{};
  bool moved = force;
  for (size_t i = 0; i < 4; ++i) {
    theta[i] = arms[i].getOneQ(s, 0);
    moved |= std::abs(theta[i] - theta_eta_rad[i]) > 1e-4;
  }
  if (!moved) return;
  act.eta = control::compute_morphology(vehicle, theta).thrust_efficiency;
  theta_eta_rad = theta;
}

void QuadrotorPlant::Impl::fill_output() {
  const SimTK::Transform& X_WB = body.getBodyTransform(s);
  const SimTK::Rotation& R = X_WB.R();
  out.t_ns = n_steps * step_ns;
  out.p_WB = to_eigen(X_WB.p());
  Eigen::Matrix3d R_WB;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) R_WB(r, c) = R.asMat33()(r, c);
  out.q_WB = Eigen::Quaterniond(R_WB).normalized();
  out.v_WB = to_eigen(body.getBodyOriginVelocity(s));
  out.omega_B = R_WB.transpose() * to_eigen(body.getBodyAngularVelocity(s));
  out.a_WB = to_eigen(body.getBodyOriginAcceleration(s));
  out.f_B = R_WB.transpose() * (out.a_WB + Eigen::Vector3d(0, 0, kGravity_mps2));
  out.on_ground = false;
  for (const SimTK::Vec3& p_B : geo.p_gear_B) out.on_ground |= (X_WB * p_B)[2] < 0.0;
  for (size_t i = 0; i < 4; ++i) {
    out.theta_rad[i] = arms[i].getOneQ(s, 0);
    out.f_rotor_N[i] = act.eta[i] * act.f_N[i];
  }
}

QuadrotorPlant::QuadrotorPlant(const msg::VehicleDescription& vehicle, const PlantParams& params)
    : impl_(std::make_unique<Impl>(vehicle, params, std::vector<FreeBodySpec>{})) {}

QuadrotorPlant::QuadrotorPlant(const msg::VehicleDescription& vehicle, const PlantParams& params,
                               const std::vector<FreeBodySpec>& free_bodies)
    : impl_(std::make_unique<Impl>(vehicle, params, free_bodies)) {}

QuadrotorPlant::~QuadrotorPlant() = default;

void QuadrotorPlant::set_motor_command(const msg::MotorCommand& cmd) { impl_->motor_cmd = cmd; }

void QuadrotorPlant::set_arm_command(const msg::ArmCommand& cmd) {
  impl_->theta_cmd_rad = cmd.theta_rad;
}

void QuadrotorPlant::step() {
  Impl& m = *impl_;
  bool moved = false;
  for (size_t i = 0; i < 4; ++i) {
    moved |= std::abs(m.arms[i].getOneQ(m.s, 0) - m.theta_tuned_rad[i]) > kRetuneAngle_rad;
  }
  if (moved) {
    m.tune_servos();
    m.s.invalidateAllCacheAtOrAbove(SimTK::Stage::Dynamics);
    m.system.realize(m.s, SimTK::Stage::Acceleration);
  }
  m.heun_step();
  m.update_actuators();
  ++m.n_steps;
  m.s.setTime(static_cast<double>(m.n_steps) * m.params.step_s);
  m.system.realize(m.s, SimTK::Stage::Acceleration);
  m.fill_output();
}

const PlantState& QuadrotorPlant::state() const { return impl_->out; }

namespace {

// The vehicle's own mass properties when free bodies share the system: its five bodies summed
// (mass, CoG in W, central inertia in W).
struct VehicleMass {
  double m = 0.0;
  SimTK::Vec3 com_W{0.0};
  SimTK::Inertia I_W{0.0};
};

template <class Body, class Arms>
VehicleMass vehicle_mass(const SimTK::State& s, const Body& body, const Arms& arms) {
  std::array<const SimTK::MobilizedBody*, 5> parts{&body, &arms[0], &arms[1], &arms[2], &arms[3]};
  VehicleMass out;
  SimTK::Vec3 mc(0.0);
  for (const SimTK::MobilizedBody* b : parts) {
    const SimTK::MassProperties& mp = b->getBodyMassProperties(s);
    out.m += mp.getMass();
    mc += mp.getMass() * (b->getBodyTransform(s) * mp.getMassCenter());
  }
  out.com_W = mc / out.m;
  for (const SimTK::MobilizedBody* b : parts) {
    const SimTK::MassProperties& mp = b->getBodyMassProperties(s);
    const SimTK::Transform& X_WB = b->getBodyTransform(s);
    const SimTK::Vec3 c_W = X_WB * mp.getMassCenter();
    out.I_W += mp.calcCentralInertia().reexpress(~X_WB.R()).shiftFromMassCenter(out.com_W - c_W, mp.getMass());
  }
  return out;
}

}  // namespace

double QuadrotorPlant::mass_kg() const {
  const Impl& m = *impl_;
  if (!m.free_bodies.empty()) return vehicle_mass(m.s, m.body, m.arms).m;
  return m.matter.calcSystemMass(m.s);
}

Eigen::Matrix3d QuadrotorPlant::inertia_about_com_B() const {
  const Impl& m = *impl_;
  const SimTK::Inertia I_W =
      m.free_bodies.empty() ? m.matter.calcSystemCentralInertiaInGround(m.s) : vehicle_mass(m.s, m.body, m.arms).I_W;
  const SimTK::Inertia I_B = I_W.reexpress(m.body.getBodyRotation(m.s));
  const SimTK::Mat33 M = I_B.toMat33();
  Eigen::Matrix3d out;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) out(r, c) = M(r, c);
  return out;
}

Eigen::Vector3d QuadrotorPlant::com_B() const {
  const Impl& m = *impl_;
  const SimTK::Vec3 p_W = m.free_bodies.empty() ? m.matter.calcSystemMassCenterLocationInGround(m.s)
                                                 : vehicle_mass(m.s, m.body, m.arms).com_W;
  return to_eigen(~m.body.getBodyTransform(m.s) * p_W);
}

double QuadrotorPlant::gear_height_m() const { return impl_->gear_height_m; }

int QuadrotorPlant::free_body_count() const { return static_cast<int>(impl_->free_bodies.size()); }

FreeBodyState QuadrotorPlant::free_body(int i) const {
  const Impl& m = *impl_;
  const SimTK::MobilizedBody::Free& b = m.free_bodies.at(static_cast<size_t>(i));
  const SimTK::Transform& X = b.getBodyTransform(m.s);
  const SimTK::Quaternion q = X.R().convertRotationToQuaternion();
  FreeBodyState out;
  out.p_W = to_eigen(X.p());
  out.q_W = Eigen::Quaterniond(q[0], q[1], q[2], q[3]);
  out.v_W = to_eigen(b.getBodyOriginVelocity(m.s));
  out.omega_W = to_eigen(b.getBodyAngularVelocity(m.s));
  return out;
}

void QuadrotorPlant::set_free_body(int i, const FreeBodyState& state, bool held) {
  Impl& m = *impl_;
  SimTK::MobilizedBody::Free& b = m.free_bodies.at(static_cast<size_t>(i));
  const Eigen::Quaterniond q = state.q_W.normalized();
  b.setQToFitTransform(m.s, SimTK::Transform(SimTK::Rotation(SimTK::Quaternion(q.w(), q.x(), q.y(), q.z())),
                                             to_simtk(state.p_W)));
  b.setUToFitAngularVelocity(m.s, to_simtk(state.omega_W));
  b.setUToFitLinearVelocity(m.s, to_simtk(state.v_W));
  m.held[static_cast<size_t>(i)] = held ? 1 : 0;
  // The next step starts from the derivative at this state.
  m.s.invalidateAllCacheAtOrAbove(SimTK::Stage::Dynamics);
  m.system.realize(m.s, SimTK::Stage::Acceleration);
}

}  // namespace swiftlet::sim
