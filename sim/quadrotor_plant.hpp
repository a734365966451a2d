// SPDX-License-Identifier: Apache-2.0
// The simulated foldable quadrotor (Simbody): a central box on a free joint, four arms on pins
// about body z at the pivots (E.12), arm angles held by slew-limited stiff PD servos, rotor thrusts
// with the first-order dynamics of (E.5) less the overlap losses of the arms' actual angles (E.4.2,
// pipelines/control/rotor_overlap.hpp) and drag torque -spin k f, linear body drag, gravity and
// penalty ground contact at four landing-gear points. Mass properties follow the part model of
// E.3.1 (E.1-E.3). Fixed-step Heun (RK2) integration at step_s, deterministic.
//
// Optionally the same Simbody world holds free rigid bodies (thrown objects, App. D): mass and
// inertia, gravity, no contact with anything; a held body feels no gravity and waits where it was
// put. Without free bodies the system is exactly the vehicle's, as before.
#pragma once
#include <memory>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "core/msg/commands.hpp"
#include "core/msg/vehicle.hpp"
#include "sim/plant_state.hpp"

namespace swiftlet::sim {

struct PlantParams {
  // Initial position of B's origin. A z below the resting height (e.g. 0) means: at rest on the
  // ground at (x, y); above it the vehicle starts at rest in the air.
  Eigen::Vector3d p0_W = Eigen::Vector3d::Zero();
  double yaw0_rad = 0.0;
  double ground_k_Npm = 1.0e4;    // per landing-gear point
  double ground_c_Nspm = 50.0;    // per landing-gear point
  double ground_mu = 0.5;         // Coulomb coefficient, regularized below ground_v_slip_mps
  double ground_v_slip_mps = 0.05;
  double gear_length_m = 0.03;    // legs below the body's bottom face, at its four corners
  double step_s = 1.0e-3;

  template <class V> void visit(V& v) {
    v.num("p0_W", p0_W, -1.0e4, 1.0e4, "initial position of B; z=0: resting on the ground, m");
    v.num("yaw0_rad", yaw0_rad, -7.0, 7.0, "initial yaw, rad");
    v.num("ground_k_Npm", ground_k_Npm, 1.0, 1.0e6, "ground stiffness per gear point, N/m");
    v.num("ground_c_Nspm", ground_c_Nspm, 0.0, 1.0e4, "ground damping per gear point, N s/m");
    v.num("ground_mu", ground_mu, 0.0, 5.0, "ground friction coefficient");
    v.num("ground_v_slip_mps", ground_v_slip_mps, 1.0e-3, 10.0,
          "slip speed below which friction is viscous, m/s");
    v.num("gear_length_m", gear_length_m, 0.0, 1.0, "landing-gear length below the body, m");
    v.num("step_s", step_s, 1.0e-5, 1.0e-2, "integration step, s");
  }
  template <class R> void valid(R& report) const {
    if (step_s != 1e-3) report("step_s", "must be 0.001 (the plant task runs on the 1 kHz base tick)");
  }
};

struct FreeBodySpec {
  double mass_kg = 0.1;
  Eigen::Vector3d inertia_kgm2 = Eigen::Vector3d::Constant(1e-4);  // principal moments about the CoM (its origin)
};

struct FreeBodyState {
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q_W = Eigen::Quaterniond::Identity();
  Eigen::Vector3d v_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d omega_W = Eigen::Vector3d::Zero();
};

class QuadrotorPlant {
 public:
  // Throws std::invalid_argument for a description Simbody cannot simulate (massless arm).
  QuadrotorPlant(const msg::VehicleDescription& vehicle, const PlantParams& params);
  QuadrotorPlant(const msg::VehicleDescription& vehicle, const PlantParams& params,
                 const std::vector<FreeBodySpec>& free_bodies);
  ~QuadrotorPlant();
  QuadrotorPlant(const QuadrotorPlant&) = delete;
  QuadrotorPlant& operator=(const QuadrotorPlant&) = delete;

  void set_motor_command(const msg::MotorCommand& cmd);  // held until the next command
  void set_arm_command(const msg::ArmCommand& cmd);
  // Advances by params.step_s. Thrusts and servo references are zero-order held over a step and
  // updated at its end, so state() shows the forces that act during the next step.
  void step();
  const PlantState& state() const;  // after the last step

  double mass_kg() const;                       // total, from Simbody
  Eigen::Matrix3d inertia_about_com_B() const;  // composite, about the CoG, in B, from Simbody
  Eigen::Vector3d com_B() const;                // CoG in B, from Simbody
  double gear_height_m() const;                 // height of B's origin above the gear contacts
  // (The vehicle's alone: free bodies are not part of it.)

  int free_body_count() const;
  FreeBodyState free_body(int i) const;  // after the last step
  // Between steps; held: gravity is cancelled so the body stays at rest where it is put.
  void set_free_body(int i, const FreeBodyState& state, bool held);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// A part of the world that moves with the plant's free bodies (thrown objects, App. D): attached
// once the plant exists, and updated right after every step, in the plant task's thread.
class PlantStepHook {
 public:
  virtual ~PlantStepHook() = default;
  virtual void attach(QuadrotorPlant& plant) = 0;
  virtual void after_step(QuadrotorPlant& plant, int64_t now_ns) = 0;
};

}  // namespace swiftlet::sim
