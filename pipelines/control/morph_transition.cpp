// SPDX-License-Identifier: Apache-2.0
#include "pipelines/control/morph_transition.hpp"

#include <algorithm>
#include <cmath>

namespace swiftlet::control {

void MorphTransition::reset(const std::array<double, 4>& theta_rad) {
  start_ = ramp_ = step_ = target_ = theta_rad;
  elapsed_s_ = duration_s_ = 0.0;
  moving_ = false;
}

void MorphTransition::set_target(const std::array<double, 4>& theta_rad) {
  if (theta_rad == target_) return;
  target_ = theta_rad;
  start_ = ramp_;  // from where the servos were sent, not from the last adaptation
  double longest = 0.0;
  for (size_t i = 0; i < 4; ++i) longest = std::max(longest, std::abs(target_[i] - start_[i]));
  moving_ = longest > 0.0;
  // The quintic 10u³ - 15u⁴ + 6u⁵ peaks at 15/8 of the mean speed.
  duration_s_ = 1.875 * longest / params_.rate_radps;
  elapsed_s_ = 0.0;
}

bool MorphTransition::advance(double dt_s) {
  if (!moving_) return false;
  elapsed_s_ += dt_s;
  const double u = std::min(1.0, elapsed_s_ / duration_s_);
  const double s = u * u * u * (10.0 + u * (-15.0 + 6.0 * u));
  double moved = 0.0;
  for (size_t i = 0; i < 4; ++i) {
    ramp_[i] = u >= 1.0 ? target_[i] : start_[i] + s * (target_[i] - start_[i]);
    moved = std::max(moved, std::abs(ramp_[i] - step_[i]));
  }
  const bool arrived = u >= 1.0;
  if (arrived) moving_ = false;
  if (!arrived && moved < params_.step_rad) return false;
  step_ = ramp_;
  return true;
}

}  // namespace swiftlet::control
