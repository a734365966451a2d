// SPDX-License-Identifier: Apache-2.0
#include "pipelines/control/rate_controller.hpp"

namespace swiftlet::control {

bool RateController::init(const msg::VehicleDescription& vehicle,
                          const RateControllerParams& params) {
  initialized_ = false;
  vehicle_ = vehicle;
  params_ = params;
  theta_rad_ = vehicle.theta_rad;
  morphology_ = compute_morphology(vehicle_, theta_rad_, overlap());
  if (!allocation_.set_model(morphology_.allocation, vehicle_.f_min_N, vehicle_.f_max_N)) {
    return false;
  }
  if (!lqr_.init(morphology_.J_B, vehicle_.alpha_s, params.lqr)) return false;
  motor_ = MotorModel(vehicle_.alpha_s);
  last_allocation_ = AllocationResult{};
  last_tau_des_.setZero();
  tau_hat_.setZero();
  initialized_ = true;
  return true;
}

bool RateController::set_arm_angles(const std::array<double, 4>& theta_rad) {
  if (!initialized_) return false;
  if (!params_.morphology_aware) {
    theta_rad_ = theta_rad;
    return true;
  }
  const MorphologyModel candidate = compute_morphology(vehicle_, theta_rad, overlap());
  ControlAllocation allocation = allocation_;
  if (!allocation.set_model(candidate.allocation, vehicle_.f_min_N, vehicle_.f_max_N)) {
    return false;
  }
  if (!lqr_.set_inertia(candidate.J_B)) return false;  // keeps the previous gains on failure
  morphology_ = candidate;
  allocation_ = allocation;
  theta_rad_ = theta_rad;
  return true;
}

msg::MotorCommand RateController::step(const msg::RateThrustCommand& cmd,
                                       const Eigen::Vector3d& omega_B, double dt_s) {
  msg::MotorCommand out;
  out.header = cmd.header;
  if (!initialized_ || !cmd.armed) {
    motor_.reset();
    last_allocation_ = AllocationResult{};
    last_allocation_.f_N.setZero();
    last_tau_des_.setZero();
    tau_hat_.setZero();
    out.armed = false;
    return out;
  }
  tau_hat_ = morphology_.allocation.bottomRows<3>() * motor_.thrust_N();
  last_tau_des_ =
      lqr_.torque_command(cmd.omega_B_des, cmd.omega_dot_B_des, omega_B, tau_hat_);
  last_allocation_ = allocation_.solve(morphology_.mass_kg * cmd.c_mps2, last_tau_des_);
  // The estimate follows what the rotors were told, saturation included (E.5).
  motor_.step(last_allocation_.f_N, dt_s);
  for (int i = 0; i < 4; ++i) out.f_des_N[static_cast<size_t>(i)] = last_allocation_.f_N(i);
  out.armed = true;
  return out;
}

}  // namespace swiftlet::control
