// SPDX-License-Identifier: Apache-2.0
#include "pipelines/mission/fold_hover_mission.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/msg/time.hpp"

namespace swiftlet::mission {
namespace {

bool is_x(const std::array<double, 4>& theta) {
  for (double t : theta) {
    if (std::abs(t - std::numbers::pi / 4) > 1e-9) return false;
  }
  return true;
}

}  // namespace

HoverMissionParams FoldHoverMission::hover_params(const FoldHoverMissionParams& p, size_t n_phases) {
  HoverMissionParams h;
  h.idle_s = p.idle_s;
  h.takeoff_height_m = p.takeoff_height_m;
  h.takeoff_time_s = p.takeoff_time_s;
  h.land_time_s = p.land_time_s;
  // Each phase: its fold, then its hold; then the unfold back before landing.
  h.hover_time_s = static_cast<double>(n_phases) * (p.transition_s + p.hold_s) + p.transition_s;
  return h;
}

FoldHoverMission::FoldHoverMission(const FoldHoverMissionParams& params, std::vector<FoldPhase> phases,
                                   const std::array<double, 4>& initial_rad)
    : params_(params), phases_(std::move(phases)), initial_rad_(initial_rad),
      hover_(hover_params(params, phases_.size())) {}

Mission::Output FoldHoverMission::step(const Inputs& in, int64_t t_ns) {
  Output out = hover_.step(in, t_ns);
  out.commands_arms = true;
  out.arm_target_rad = initial_rad_;
  msg::MissionMode shown = out.mode;
  if (out.mode == msg::MissionMode::Hover) {
    if (out.mode_changed) hover_entered_ns_ = t_ns;
    // Phase k: its fold during [k P, k P + transition_s), its hold until (k + 1) P; phase n is
    // the way back to the initial morphology.
    const double t = ns_to_s(t_ns - hover_entered_ns_);
    const double period = params_.transition_s + params_.hold_s;
    const size_t k = std::min(static_cast<size_t>(t / period), phases_.size());
    const std::array<double, 4>& from = k == 0 ? initial_rad_ : phases_[k - 1].theta_rad;
    if (k < phases_.size()) out.arm_target_rad = phases_[k].theta_rad;
    const bool moving = t - static_cast<double>(k) * period < params_.transition_s && out.arm_target_rad != from;
    if (moving) shown = is_x(out.arm_target_rad) ? msg::MissionMode::Unfold : msg::MissionMode::Fold;
  }
  out.mode_changed = shown != shown_;
  shown_ = shown;
  out.mode = shown;
  return out;
}

}  // namespace swiftlet::mission
