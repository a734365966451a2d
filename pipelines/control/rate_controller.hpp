// SPDX-License-Identifier: Apache-2.0
// The 1 kHz rate-loop pipeline (App. E.3): mass-normalized thrust + desired body rates in, rotor
// thrusts out. Morphology model (E.1–E.3, E.12) -> rate LQR (E.7–E.10, E.9) -> allocation
// (E.11–E.12) -> motor model (E.5) that estimates the torque fed back in E.9. Arm-angle changes
// recompute model and gains with a warm-started Riccati solve. No allocation after init().
#pragma once
#include <array>

#include <Eigen/Core>

#include "core/msg/commands.hpp"
#include "core/msg/vehicle.hpp"
#include "pipelines/control/control_allocation.hpp"
#include "pipelines/control/morph_transition.hpp"
#include "pipelines/control/morphology_model.hpp"
#include "pipelines/control/motor_model.hpp"
#include "pipelines/control/rate_lqr.hpp"

namespace swiftlet::control {

struct RateControllerParams {
  RateLqrParams lqr;
  // Baselines of App. E's claim: false keeps the model, gains and allocation of the initial arm
  // angles whatever the arms do (a rigid-frame controller on a folding vehicle); false for
  // overlap_compensation leaves the overlap losses (E.4.2) out of the allocation.
  bool morphology_aware = true;
  bool overlap_compensation = true;
  MorphTransitionParams transition;  // how the rate loop walks the arms to a new morphology

  template <class V> void visit(V& v) {
    v.section("lqr", lqr);
    v.section("transition", transition);
    v.flag("morphology_aware", morphology_aware, "re-solve model, gains and allocation when the arms move (E.3.2)");
    v.flag("overlap_compensation", overlap_compensation, "allocate with the propellers' overlap losses (E.4.2)");
  }
};

class RateController {
 public:
  // Allocates nothing after this; computes morphology, cold Riccati, allocation inverse. Uses the
  // vehicle's theta_rad as the initial arm angles.
  bool init(const msg::VehicleDescription& vehicle, const RateControllerParams& params);
  // Morphology change: recompute model, warm-started Riccati; returns false (keeps the old model,
  // gains and allocation) on failure. Not morphology_aware: records the angles, changes nothing.
  bool set_arm_angles(const std::array<double, 4>& theta_rad);
  // One tick: cmd.c_mps2 is mass-normalized collective thrust (T = mass * c), omega_B the
  // bias-corrected gyro. Returns rotor thrusts; cmd.armed == false -> all zero and state reset.
  msg::MotorCommand step(const msg::RateThrustCommand& cmd, const Eigen::Vector3d& omega_B,
                         double dt_s);

  const MorphologyModel& morphology() const { return morphology_; }
  const Eigen::Matrix<double, 3, 6>& gain() const { return lqr_.gain(); }
  const RateLqr& lqr() const { return lqr_; }
  const std::array<double, 4>& arm_angles() const { return theta_rad_; }
  // Diagnostics of the last step().
  const AllocationResult& last_allocation() const { return last_allocation_; }
  const Eigen::Vector3d& last_tau_des() const { return last_tau_des_; }
  const Eigen::Vector3d& tau_hat() const { return tau_hat_; }

 private:
  msg::VehicleDescription vehicle_;
  RateControllerParams params_;
  std::array<double, 4> theta_rad_{};
  MorphologyModel morphology_;
  RateLqr lqr_;
  ControlAllocation allocation_;
  MotorModel motor_;
  AllocationResult last_allocation_;
  Eigen::Vector3d last_tau_des_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d tau_hat_ = Eigen::Vector3d::Zero();
  bool initialized_ = false;

  Overlap overlap() const { return params_.overlap_compensation ? Overlap::Model : Overlap::Ignore; }
};

}  // namespace swiftlet::control
