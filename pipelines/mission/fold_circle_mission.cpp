// SPDX-License-Identifier: Apache-2.0
#include "pipelines/mission/fold_circle_mission.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/msg/time.hpp"

namespace swiftlet::mission {

FoldCircleMission::FoldCircleMission(const FoldCircleMissionParams& params, std::vector<FoldPhase> phases,
                                     const std::array<double, 4>& initial_rad)
    : params_(params), phases_(std::move(phases)), initial_rad_(initial_rad), circle_(params.circle),
      target_(initial_rad) {}

Mission::Output FoldCircleMission::step(const Inputs& in, int64_t t_ns) {
  Output out = circle_.step(in, t_ns);
  std::array<double, 4> target = target_;
  if (out.mode == msg::MissionMode::Track) {
    if (track_since_ns_ < 0) track_since_ns_ = t_ns;
    const double tau = ns_to_s(t_ns - track_since_ns_);
    const auto k = static_cast<size_t>(std::floor(tau / params_.interval_s));
    if (k >= 1) target = phases_[std::min(k, phases_.size()) - 1].theta_rad;
  } else if (track_since_ns_ >= 0) {
    laps_done_ = true;  // the final hover: back to the initial morphology
  }
  if (laps_done_) target = initial_rad_;
  if (target != target_) {
    target_ = target;
    target_since_ns_ = t_ns;
  }
  out.commands_arms = true;
  out.arm_target_rad = target_;
  msg::MissionMode shown = out.mode;
  if (target_since_ns_ > 0 && ns_to_s(t_ns - target_since_ns_) < params_.transition_s) {
    shown = target_ == initial_rad_ ? msg::MissionMode::Unfold : msg::MissionMode::Fold;
  }
  out.mode_changed = shown != shown_;
  shown_ = shown;
  out.mode = shown;
  return out;
}

}  // namespace swiftlet::mission
