// SPDX-License-Identifier: Apache-2.0
#include "pipelines/mission/gap_mission.hpp"

#include <cmath>
#include <numbers>

#include "core/msg/reference_sampling.hpp"
#include "core/msg/time.hpp"
#include "pipelines/mission/reference_building.hpp"

namespace swiftlet::mission {

GapMission::GapMission(const GapMissionParams& params, const msg::GapDescription& gap)
    : params_(params), planner_(std::make_unique<planning::GapApproachPlanner>(params.approach)) {
  gap_.p_G = gap.center_W;
  gap_.R_G = gap.R_WG();
  gap_.width_m = gap.width_m;
  gap_.height_m = gap.height_m;
}

void GapMission::enter(Phase phase, msg::MissionMode mode, int64_t t_ns) {
  phase_ = phase;
  phase_t0_ns_ = t_ns;
  changed_ = changed_ || mode != mode_;
  mode_ = mode;
}

msg::ReferenceSegment GapMission::approach_segment(int64_t t0_ns) const {
  const planning::ApproachPlan& plan = planner_->current();
  const double T = plan.prim.duration_s();
  return planning::to_segment(plan.prim, t0_ns, yaw_, unwrap_near(yaw_, planner_->yaw_at(T)), true);
}

GapMission::Output GapMission::step(const Inputs& in, int64_t t_ns) {
  const msg::StateEstimate& x = in.estimate;
  changed_ = false;
  const double t_phase = ns_to_s(t_ns - phase_t0_ns_);
  switch (phase_) {
    case Phase::Idle: {
      ref_ = hold_segment(x.p_WB, yaw_of(x.q_WB), t_ns, false);
      if (idle_.passed(x, t_ns, params_.idle_s)) {
        yaw_ = yaw_of(x.q_WB);
        planning::AxisState3 a, b;
        a.p = x.p_WB;
        b.p = params_.hover_W;
        ref_ = min_jerk_segment(a, b, params_.takeoff_time_s, yaw_, yaw_, t_ns);
        enter(Phase::Takeoff, msg::MissionMode::Takeoff, t_ns);
      }
      break;
    }
    case Phase::Takeoff:
      if (t_phase >= params_.takeoff_time_s) {
        ref_ = hold_segment(params_.hover_W, yaw_, t_ns, true);
        enter(Phase::Settle, msg::MissionMode::Hover, t_ns);
      }
      break;
    case Phase::Settle:
      if (t_phase >= params_.settle_s) {
        traverse_ = planning::plan_traverse(gap_, params_.traverse);
        const bool ok = traverse_.ok && planner_->plan(params_.hover_W, gap_, traverse_).ok;
        if (!ok) {
          ref_ = hold_segment(params_.hover_W, yaw_, t_ns, true);
          enter(Phase::Failed, msg::MissionMode::Failsafe, t_ns);
          break;
        }
        planned_ = true;
        // Fly to the selected approach start, turning to the yaw the approach starts with.
        planning::AxisState3 a, b;
        a.p = params_.hover_W;
        b.p = planner_->current().prim.position(0.0);
        const double yaw_start = unwrap_near(yaw_, planner_->yaw_at(0.0));
        ref_ = min_jerk_segment(a, b, params_.transfer_time_s, yaw_, yaw_start, t_ns);
        yaw_ = yaw_start;
        enter(Phase::Transfer, msg::MissionMode::Hover, t_ns);
      }
      break;
    case Phase::Transfer:
      if (t_phase >= params_.transfer_time_s) {
        ref_ = hold_segment(planner_->current().prim.position(0.0), yaw_, t_ns, true);
        enter(Phase::StartSettle, msg::MissionMode::Hover, t_ns);
      }
      break;
    case Phase::StartSettle:
      if (t_phase >= params_.start_settle_s) {
        approach_t0_ns_ = t_ns;
        approach_end_ns_ = t_ns + s_to_ns(planner_->current().prim.duration_s());
        ref_ = approach_segment(t_ns);
        enter(Phase::Approach, msg::MissionMode::GapApproach, t_ns);
      }
      break;
    case Phase::Approach: {
      const double t_remaining = ns_to_s(approach_end_ns_ - t_ns);
      if (t_remaining <= 0.0) {
        // Hand over to the ballistic traverse from its planned initial state (A.5).
        traverse_yaw_ = unwrap_near(yaw_, ref_.yaw1_rad);
        msg::ReferenceSegment seg = hold_segment(traverse_.p0, traverse_yaw_, t_ns, true);
        seg.duration_s = traverse_.t_exit_s;
        seg.coeffs.col(1) = traverse_.v0;
        seg.coeffs.col(2) = 0.5 * traverse_.a;
        ref_ = seg;
        enter(Phase::Traverse, msg::MissionMode::GapTraverse, t_ns);
        break;
      }
      // Replan from the current estimate (position, velocity) and the reference's acceleration,
      // so estimation errors far from the gap are corrected while the plan stays smooth.
      const msg::ReferenceState r = msg::sample(ref_, t_ns);
      planning::AxisState3 now;
      now.p = x.p_WB;
      now.v = x.v_WB;
      now.a = r.a_W;
      const planning::ReplanResult rr = planner_->replan(now, t_remaining);
      if (rr.replanned) {
        ++replans_;
        yaw_ = r.yaw_rad;
        approach_end_ns_ = t_ns + s_to_ns(rr.duration_s);
        ref_ = approach_segment(t_ns);
      } else {
        ++replans_kept_;
      }
      break;
    }
    case Phase::Traverse:
      if (t_phase >= traverse_.t_exit_s) {
        // Recovery (A.2.6): from the exit state (p, v, a = g_Π) to rest, level, ahead of the gap.
        planning::AxisState3 a, b;
        a.p = traverse_.position(traverse_.t_exit_s);
        a.v = traverse_.velocity(traverse_.t_exit_s);
        a.a = traverse_.a;
        b.p = a.p + 0.5 * params_.recover_time_s * a.v;  // the distance a min-jerk stop covers
        rest_W_ = b.p;
        ref_ = min_jerk_segment(a, b, params_.recover_time_s, traverse_yaw_, traverse_yaw_, t_ns);
        enter(Phase::Recover, msg::MissionMode::Recover, t_ns);
      }
      break;
    case Phase::Recover:
      if (t_phase >= params_.recover_time_s) {
        ref_ = hold_segment(rest_W_, traverse_yaw_, t_ns, true);
        enter(Phase::FinalHover, msg::MissionMode::Hover, t_ns);
      }
      break;
    case Phase::FinalHover:
    case Phase::Failed:
      break;
  }
  Output out;
  out.reference = ref_;
  out.mode = mode_;
  out.mode_changed = changed_;
  out.done = (phase_ == Phase::FinalHover && ns_to_s(t_ns - phase_t0_ns_) >= params_.final_hover_s) ||
             phase_ == Phase::Failed;
  return out;
}

}  // namespace swiftlet::mission
