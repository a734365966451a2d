// SPDX-License-Identifier: Apache-2.0
// The `gap` mission (Appendix A), oracle perception (gap pose known, state from the EKF), run by
// the 50 Hz mission task: Idle → Takeoff → Hover (settle, then plan the traverse (A.2.1–A.2.2)
// and the approach (A.2.3–A.2.5), fly to the approach start) → GapApproach (execute, replanning
// from the current estimate every step, keeping the last plan when replanning fails, A.5.1) →
// GapTraverse (the ballistic trajectory, A.5) → Recover (A.2.6: min-jerk from the exit state to
// rest: attitude and velocity first, position last) → Hover (done).
#pragma once
#include <cstdint>
#include <memory>

#include <Eigen/Core>

#include "core/msg/gap_description.hpp"
#include "pipelines/mission/mission.hpp"
#include "pipelines/mission/mode_clock.hpp"
#include "pipelines/planning/gap_approach.hpp"
#include "pipelines/planning/gap_traverse.hpp"

namespace swiftlet::mission {

struct GapMissionParams {
  double idle_s = 1.0;
  Eigen::Vector3d hover_W = Eigen::Vector3d(0.0, 0.0, 1.5);  // where to take off to and plan from
  double takeoff_time_s = 3.0;
  double settle_s = 1.5;        // hover before planning
  double transfer_time_s = 2.5; // hover point → approach start
  double start_settle_s = 1.0;  // hold at the approach start
  double recover_time_s = 1.5;  // exit state → rest
  double final_hover_s = 2.0;   // hover after recovery, then done
  planning::TraverseParams traverse;
  planning::ApproachParams approach;

  template <class V> void visit(V& v) {
    v.num("idle_s", idle_s, 0.0, 60.0, "time on the ground before take-off, s");
    v.num("hover_W", hover_W, -1e3, 1e3, "hover point in W the approach is planned from, m");
    v.num("takeoff_time_s", takeoff_time_s, 0.5, 60.0, "take-off duration, s");
    v.num("settle_s", settle_s, 0.0, 60.0, "hover time before planning, s");
    v.num("transfer_time_s", transfer_time_s, 0.3, 60.0, "time to fly to the approach start, s");
    v.num("start_settle_s", start_settle_s, 0.0, 60.0, "hold at the approach start, s");
    v.num("recover_time_s", recover_time_s, 0.3, 10.0, "time to come to rest after the gap, s");
    v.num("final_hover_s", final_hover_s, 0.0, 60.0, "hover after recovery before the mission ends, s");
    v.section("traverse", traverse);
    v.section("approach", approach);
  }
};

class GapMission final : public Mission {
 public:
  GapMission(const GapMissionParams& params, const msg::GapDescription& gap);
  Output step(const Inputs& in, int64_t t_ns) override;
  const planning::TraverseTrajectory& traverse() const { return traverse_; }
  bool planned() const { return planned_; }
  uint64_t replans() const { return replans_; }
  uint64_t replans_kept() const { return replans_kept_; }

 private:
  enum class Phase { Idle, Takeoff, Settle, Transfer, StartSettle, Approach, Traverse, Recover, FinalHover, Failed };
  void enter(Phase phase, msg::MissionMode mode, int64_t t_ns);
  msg::ReferenceSegment approach_segment(int64_t t0_ns) const;

  GapMissionParams params_;
  planning::GapPose gap_;
  planning::TraverseTrajectory traverse_;
  std::unique_ptr<planning::GapApproachPlanner> planner_;
  Phase phase_ = Phase::Idle;
  msg::MissionMode mode_ = msg::MissionMode::Idle;
  bool changed_ = false;
  bool planned_ = false;
  int64_t phase_t0_ns_ = 0;
  IdleGate idle_;
  int64_t approach_t0_ns_ = 0;     // when the current approach primitive started
  int64_t approach_end_ns_ = 0;    // when the traverse starts
  double yaw_ = 0.0;
  double traverse_yaw_ = 0.0;
  Eigen::Vector3d rest_W_ = Eigen::Vector3d::Zero();
  uint64_t replans_ = 0;
  uint64_t replans_kept_ = 0;
  msg::ReferenceSegment ref_;
};

}  // namespace swiftlet::mission
