// SPDX-License-Identifier: Apache-2.0
// In-flight morphology transitions (E.3.2): "whenever an arm is required to reach a new position,
// the rotation necessary to obtain it is divided into small steps and, for each step, the
// controller is adapted". The arms move together along a straight line in angle space (each at
// its share of the rate, so all arrive at once and the CoG moves smoothly), and the line is cut
// into steps of at most step_rad on any arm: at each step the rate loop re-solves model, gains and
// allocation (warm-started Riccati, E.10). The servos follow the line itself (ramp()), not the
// staircase: a servo told to jump 0.05 rad every 25 ms starts and stops the arms 40 times a
// second, and the reaction torques kick the body (measured: a random-morphology fold of 0.43 m
// with the EKF gating its pose updates, 0.12 m on the line). Pure, allocation-free.
#pragma once
#include <array>

namespace swiftlet::control {

struct MorphTransitionParams {
  double rate_radps = 2.0;  // the fastest arm's speed along the transition (servos: 6 rad/s)
  double step_rad = 0.05;   // largest change of any arm between two adaptations

  template <class V> void visit(V& v) {
    v.num("rate_radps", rate_radps, 0.01, 100.0, "speed of the fastest arm during a transition, rad/s");
    v.num("step_rad", step_rad, 1e-3, 1.0, "largest arm-angle change between two controller adaptations (E.3.2), rad");
  }
};

class MorphTransition {
 public:
  explicit MorphTransition(const MorphTransitionParams& params = {}) : params_(params) {}
  // At rest in theta (no transition).
  void reset(const std::array<double, 4>& theta_rad);
  // A new goal; the transition starts from where the arms are commanded now (ramp()).
  void set_target(const std::array<double, 4>& theta_rad);
  // Advances the transition by dt; true when a new step is due, whose angles step() then holds.
  bool advance(double dt_s);

  const std::array<double, 4>& step() const { return step_; }
  const std::array<double, 4>& ramp() const { return ramp_; }  // where the arms should be now
  const std::array<double, 4>& target() const { return target_; }
  bool moving() const { return moving_; }

 private:
  MorphTransitionParams params_;
  std::array<double, 4> start_{};   // where the line begins
  std::array<double, 4> ramp_{};    // continuous position along the line
  std::array<double, 4> step_{};    // the last step commanded
  std::array<double, 4> target_{};
  double elapsed_s_ = 0.0, duration_s_ = 0.0;
  bool moving_ = false;
};

}  // namespace swiftlet::control
