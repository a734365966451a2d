// SPDX-License-Identifier: Apache-2.0
// The Failsafe overlay (issue 12): one state machine around every mission that takes over in
// the air when flying on is no longer safe, in mode Failsafe, and lands.
//
//   Passing (the mission flies) ─estimate Lost─→ BlindDescent
//                               ─a deadline storm in the executive (Inputs::deadline_storm)─→ Holding
//   Holding: hover in place (where it engaged) for hold_s on the healthy estimate, then
//   Landing: LandDescent to the take-off height (the estimate's height while on the ground).
//   BlindDescent: the estimate's position is not to be flown on (estimation::EstimatorHealth::Lost):
//   level attitude and a constant sink rate on the IMU-propagated velocity — the reference is
//   re-pinned to the estimate every step, so the position controller's position error stays ~0
//   and only its velocity and attitude loops act; it sinks at blind_sink_mps, faster (up to
//   blind_fast_sink_mps) while the estimate says it is high. Motors off at touch-down: the
//   velocity the IMU sees stops (above half the sink rate, which the controller would not allow
//   in the air) for touchdown_hold_s. A dead-reckoned estimate drifts, though (on the simulated
//   MEMS IMU ~0.04 m/s² vertically and ~0.1 m/s² horizontally from the attitude error: metres
//   within ten seconds), and a vehicle that sinks slower than it believes may never read
//   "stopped", so the descent is kept short and also ends once the estimate has come down 1.5×
//   the highest height above take-off it had in it, + 0.3 m; after blind_timeout_s in any case.
//   Holding or Landing ─estimate Lost─→ BlindDescent.  Landing/BlindDescent ─touch-down→ Landed
//   (done; the mission is over).
// The wrapped mission keeps stepping (its sensors drain) but no longer flies. Engages only in the
// air (the mission armed); on the ground a lost estimate just keeps the motors off. Pure.
#pragma once
#include <cstdint>
#include <memory>

#include "pipelines/mission/land_descent.hpp"
#include "pipelines/mission/mission.hpp"

namespace swiftlet::mission {

struct FailsafeParams {
  bool enabled = true;              // false: the mission flies on whatever happens (baseline)
  double hold_s = 3.0;              // Holding before Landing
  int storm_overruns = 5;           // overruns in a row of one task that make a deadline storm
  double blind_sink_mps = 0.5;      // BlindDescent's sink rate
  double blind_fast_sink_mps = 1.5; // ... while higher than 2 m above take-off
  double blind_timeout_s = 30.0;    // BlindDescent at most this long
  double touchdown_hold_s = 0.5;    // BlindDescent: vertical speed below half the sink rate this long
  LandDescentParams land;

  template <class V> void visit(V& v) {
    v.flag("enabled", enabled, "take over in the air when the estimate is lost (or on a trigger) and land");
    v.num("hold_s", hold_s, 0.0, 600.0, "hover in place this long before landing, s");
    v.num("storm_overruns", storm_overruns, 1, 100000,
          "overruns in a row of one flight task that are a deadline storm (the executive's; hover, then land)");
    v.num("blind_sink_mps", blind_sink_mps, 0.05, 3.0, "sink rate of the blind descent on a lost estimate, m/s");
    v.num("blind_fast_sink_mps", blind_fast_sink_mps, 0.05, 5.0,
          "blind descent: sink rate while higher than 2 m above take-off, m/s");
    v.num("blind_timeout_s", blind_timeout_s, 1.0, 600.0, "longest blind descent: then motors off, s");
    v.num("touchdown_hold_s", touchdown_hold_s, 0.05, 10.0,
          "blind descent: stopped (vertical speed below half the sink rate) this long is touch-down, s");
  }
};

class FailsafeOverlay final : public Mission {
 public:
  enum class Phase { Passing, Holding, Landing, BlindDescent, Landed };
  enum class Cause : uint8_t { None = 0, EstimateLost, DeadlineStorm };

  FailsafeOverlay(std::unique_ptr<Mission> inner, const FailsafeParams& params);
  Output step(const Inputs& in, int64_t t_ns) override;

  Phase phase() const { return phase_; }
  Cause cause() const { return cause_; }
  int64_t engaged_at_ns() const { return engaged_at_ns_; }
  uint64_t engagements() const { return engagements_; }
  const Mission& inner() const { return *inner_; }
  const SpeedGovernor* speed_governor() const override { return inner_->speed_governor(); }
  double lowest_speed_cap_mps() const override { return inner_->lowest_speed_cap_mps(); }
  std::span<const msg::GroundCommandResult> command_results() const override { return inner_->command_results(); }

 private:
  void take_over(Phase phase, Cause cause, const msg::StateEstimate& x, int64_t t_ns);
  void blind(const msg::StateEstimate& x, int64_t t_ns);

  std::unique_ptr<Mission> inner_;
  FailsafeParams p_;
  Phase phase_ = Phase::Passing;
  Cause cause_ = Cause::None;
  bool reported_ = false;  // the Failsafe mode change went out
  int64_t engaged_at_ns_ = -1;
  int64_t phase_since_ns_ = 0;
  int64_t still_since_ns_ = -1;
  double blind_top_m_ = 0.0;  // the highest estimated height above take-off in the blind descent
  uint64_t engagements_ = 0;
  double ground_z_ = 0.0;
  bool has_ground_ = false;
  double yaw_ = 0.0;
  Eigen::Vector3d hold_W_ = Eigen::Vector3d::Zero();
  LandDescent land_;
  msg::ReferenceSegment ref_;
};

const char* to_string(FailsafeOverlay::Phase p);
const char* to_string(FailsafeOverlay::Cause c);

}  // namespace swiftlet::mission
