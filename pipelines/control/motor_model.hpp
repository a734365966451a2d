// SPDX-License-Identifier: Apache-2.0
// First-order rotor-thrust model (E.5), alpha f_dot = f_des - f, discretized exactly for a
// command held over dt: f += (1 - exp(-dt/alpha)) (f_des - f). The rate loop runs it on its own
// commands to estimate the thrusts, hence tau_hat of E.9, without rotor-speed feedback.
#pragma once
#include <cmath>

#include <Eigen/Core>

namespace swiftlet::control {

class MotorModel {
 public:
  explicit MotorModel(double alpha_s = 0.03) : alpha_s_(alpha_s) {}

  void set_time_constant(double alpha_s) {
    alpha_s_ = alpha_s;
    last_dt_s_ = -1.0;
  }
  void reset(const Eigen::Vector4d& f_N = Eigen::Vector4d::Zero()) { f_N_ = f_N; }

  // Advances the estimate by dt with f_des held; ignores non-positive or non-finite dt.
  void step(const Eigen::Vector4d& f_des_N, double dt_s) {
    if (!(dt_s > 0.0) || !std::isfinite(dt_s)) return;
    if (dt_s != last_dt_s_) {  // the loop period is constant: exp() once, not every tick
      last_dt_s_ = dt_s;
      gain_ = -std::expm1(-dt_s / alpha_s_);
    }
    f_N_ += gain_ * (f_des_N - f_N_);
  }

  const Eigen::Vector4d& thrust_N() const { return f_N_; }

 private:
  double alpha_s_;
  double last_dt_s_ = -1.0;
  double gain_ = 0.0;
  Eigen::Vector4d f_N_ = Eigen::Vector4d::Zero();
};

}  // namespace swiftlet::control
