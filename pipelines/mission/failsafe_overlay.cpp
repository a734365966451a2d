// SPDX-License-Identifier: Apache-2.0
#include "pipelines/mission/failsafe_overlay.hpp"

#include <algorithm>
#include <cmath>

#include "core/msg/time.hpp"
#include "pipelines/mission/reference_building.hpp"

namespace swiftlet::mission {

FailsafeOverlay::FailsafeOverlay(std::unique_ptr<Mission> inner, const FailsafeParams& params)
    : inner_(std::move(inner)), p_(params), land_(params.land) {}

void FailsafeOverlay::take_over(Phase phase, Cause cause, const msg::StateEstimate& x, int64_t t_ns) {
  if (phase_ == Phase::Passing) {
    ++engagements_;
    engaged_at_ns_ = t_ns;
    yaw_ = yaw_of(x.q_WB);
    hold_W_ = x.p_WB;
    ref_ = hold_segment(hold_W_, yaw_, t_ns, true);
  }
  phase_ = phase;
  cause_ = cause;
  phase_since_ns_ = t_ns;
  still_since_ns_ = -1;
  if (phase == Phase::BlindDescent) blind_top_m_ = x.p_WB.z() - ground_z_;
}

// Level, sinking, on the IMU-propagated velocity (the header's why).
void FailsafeOverlay::blind(const msg::StateEstimate& x, int64_t t_ns) {
  const double height_m = x.p_WB.z() - ground_z_;
  blind_top_m_ = std::max(blind_top_m_, height_m);
  const double sink = has_ground_ && height_m > 2.0 ? std::max(p_.blind_fast_sink_mps, p_.blind_sink_mps) : p_.blind_sink_mps;
  ref_ = hold_segment(x.p_WB, yaw_, t_ns, true);
  ref_.duration_s = 1.0;
  ref_.coeffs.col(1) = Eigen::Vector3d(0.0, 0.0, -sink);
  const double in_phase_s = ns_to_s(t_ns - phase_since_ns_);
  const bool stopped = in_phase_s > 1.0 && x.v_WB.z() > -0.5 * sink;
  if (stopped) {
    if (still_since_ns_ < 0) still_since_ns_ = t_ns;
  } else {
    still_since_ns_ = -1;
  }
  const bool touched_down = still_since_ns_ >= 0 && ns_to_s(t_ns - still_since_ns_) >= p_.touchdown_hold_s;
  const bool surely_down = has_ground_ && height_m < -0.5 * std::max(blind_top_m_, 0.0) - 0.3;
  if (touched_down || surely_down || in_phase_s >= p_.blind_timeout_s) {
    phase_ = Phase::Landed;
    ref_ = hold_segment(x.p_WB, yaw_, t_ns, false);
  }
}

Mission::Output FailsafeOverlay::step(const Inputs& in, int64_t t_ns) {
  Output inner = inner_->step(in, t_ns);  // always: its inputs drain, its state stays current
  const msg::StateEstimate& x = in.estimate;
  const bool lost = x.health == msg::EstimatorHealth::Lost;
  if (phase_ == Phase::Passing) {
    if (!inner.reference.armed && x.valid && !lost) {
      ground_z_ = x.p_WB.z();
      has_ground_ = true;
    }
    const bool airborne = inner.reference.armed && inner.mode != msg::MissionMode::Idle &&
                          inner.mode != msg::MissionMode::Landed;
    if (p_.enabled && airborne && lost) {
      take_over(Phase::BlindDescent, Cause::EstimateLost, x, t_ns);
    } else if (p_.enabled && airborne && in.deadline_storm) {
      take_over(Phase::Holding, Cause::DeadlineStorm, x, t_ns);
    }
    if (phase_ == Phase::Passing) return inner;
  }

  if (lost && (phase_ == Phase::Holding || phase_ == Phase::Landing)) {
    take_over(Phase::BlindDescent, Cause::EstimateLost, x, t_ns);
  }
  switch (phase_) {
    case Phase::Holding:
      if (ns_to_s(t_ns - phase_since_ns_) >= p_.hold_s) {
        if (has_ground_) {
          phase_ = Phase::Landing;
          phase_since_ns_ = t_ns;
          ref_ = land_.begin(hold_W_, ground_z_, yaw_, t_ns);
        } else {
          take_over(Phase::BlindDescent, cause_, x, t_ns);  // no known ground to land on
        }
      }
      break;
    case Phase::Landing:
      if (land_.step(x, t_ns, ref_)) phase_ = Phase::Landed;
      break;
    case Phase::BlindDescent:
      blind(x, t_ns);
      break;
    case Phase::Landed:
    case Phase::Passing:
      break;
  }
  Output o;
  o.reference = ref_;
  o.mode = msg::MissionMode::Failsafe;
  o.mode_changed = !reported_;
  reported_ = true;
  o.done = phase_ == Phase::Landed;
  o.commands_arms = inner.commands_arms;  // the arms stay where the mission has them
  o.arm_target_rad = inner.arm_target_rad;
  return o;
}

const char* to_string(FailsafeOverlay::Phase p) {
  switch (p) {
    case FailsafeOverlay::Phase::Passing: return "passing";
    case FailsafeOverlay::Phase::Holding: return "holding";
    case FailsafeOverlay::Phase::Landing: return "landing";
    case FailsafeOverlay::Phase::BlindDescent: return "blind_descent";
    case FailsafeOverlay::Phase::Landed: return "landed";
  }
  return "?";
}

const char* to_string(FailsafeOverlay::Cause c) {
  switch (c) {
    case FailsafeOverlay::Cause::None: return "none";
    case FailsafeOverlay::Cause::EstimateLost: return "estimate_lost";
    case FailsafeOverlay::Cause::DeadlineStorm: return "deadline_storm";
  }
  return "?";
}

}  // namespace swiftlet::mission
