// SPDX-License-Identifier: Apache-2.0
// The `pampc_hover_to_hover` mission (B.5.2, Fig. B.4/B.7), 50 Hz: Idle → Takeoff (min-jerk to
// p1, heading towards p2) → Hover at p1 (settle, point of interest on) → Track (the pose jump to
// p2 at equal height: a step of the reference, or a fast min-jerk, then hold p2) → Hover (done).
// The point of interest sits ahead of the vehicle and below it, so pitching forward to accelerate
// pushes it out at the top of the 45°-down camera's image; climbing brings it back to the centre.
#pragma once
#include <cstdint>

#include <Eigen/Core>

#include "pipelines/mission/mission.hpp"
#include "pipelines/mission/mode_clock.hpp"

namespace swiftlet::mission {

struct PampcHoverToHoverParams {
  enum class Jump { Step, MinJerk };
  double idle_s = 1.0;
  Eigen::Vector3d p1_W = Eigen::Vector3d(0.0, 0.0, 1.5);
  Eigen::Vector3d p2_W = Eigen::Vector3d(0.0, 3.0, 1.5);  // equal height (B.5.2)
  Eigen::Vector3d poi_W = Eigen::Vector3d(0.0, 4.5, 0.0);  // ahead, on the floor
  Jump jump = Jump::Step;     // step: the reference jumps to p2 and holds it (B.5.2 "pose jump")
  double jump_time_s = 1.0;   // min-jerk duration when jump = min_jerk
  double takeoff_time_s = 3.0;
  double settle_s = 2.0;      // hover at p1 before the jump
  double hold_s = 3.0;        // hover at p2 after the jump (step: after the jump is requested)

  template <class V> void visit(V& v) {
    v.num("idle_s", idle_s, 0.0, 60.0, "time on the ground before take-off, s");
    v.num("p1_W", p1_W, -1e3, 1e3, "hover pose before the jump, m");
    v.num("p2_W", p2_W, -1e3, 1e3, "hover pose after the jump (same height as p1 in B.5.2), m");
    v.num("poi_W", poi_W, -1e3, 1e3, "point of interest (feature centroid) in W, m");
    v.choice("jump", jump, {{"step", Jump::Step}, {"min_jerk", Jump::MinJerk}}, "step | min_jerk");
    v.num("jump_time_s", jump_time_s, 0.2, 30.0, "duration of the min-jerk jump, s");
    v.num("takeoff_time_s", takeoff_time_s, 0.5, 60.0, "take-off duration to p1, s");
    v.num("settle_s", settle_s, 0.0, 60.0, "hover at p1 before the jump, s");
    v.num("hold_s", hold_s, 0.5, 60.0, "hover at p2 after the jump before the mission ends, s");
  }
};

class PampcHoverToHoverMission final : public Mission {
 public:
  explicit PampcHoverToHoverMission(const PampcHoverToHoverParams& params);
  Output step(const Inputs& in, int64_t t_ns) override;
  msg::MissionMode mode() const { return clock_.mode(); }
  double heading_rad() const { return yaw_; }

 private:

  PampcHoverToHoverParams params_;
  double yaw_ = 0.0;  // body x from p1 towards p2
  ModeClock clock_;
  IdleGate idle_;
  bool done_ = false;
  msg::ReferenceSegment ref_;
};

}  // namespace swiftlet::mission
