// SPDX-License-Identifier: Apache-2.0
#include "pipelines/planning/gap_approach.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "core/msg/gravity.hpp"
#include "gap_test_util.hpp"
#include "pipelines/planning/gap_camera_yaw.hpp"

namespace swiftlet::planning {
namespace {

using test::make_gap;
const Eigen::Vector3d kG = gravity_W();

ApproachParams small_grid() {
  ApproachParams p;
  p.n_start_x = 6;
  p.n_start_y = 5;
  p.n_start_z = 4;
  p.n_durations = 8;
  p.T_min_s = 1.0;
  p.T_max_s = 3.5;
  return p;
}

// Hover ~3 m in front of the gap, against the traverse direction, at the gap's height.
Eigen::Vector3d hover_point(const GapPose& gap) {
  Eigen::Vector3d back = -gap.R_G.col(2);
  back.z() = 0.0;
  return gap.p_G + 3.0 * back.normalized();
}

void expect_ends_at_traverse_start(const MinJerkPrimitive& prim, const TraverseTrajectory& tr) {
  const double T = prim.duration_s();
  EXPECT_LT((prim.position(T) - tr.p0).norm(), 1e-9);
  EXPECT_LT((prim.velocity(T) - tr.v0).norm(), 1e-9);
  EXPECT_LT((prim.acceleration(T) - tr.a).norm(), 1e-9);
}

TEST(GapApproach, FeasiblePlanForRollPitchGrid) {
  // Thrust at the traverse start is |⟨g, e3⟩| = g cos(roll) cos(pitch): 2.2 m/s² at 75°/30°, so the
  // vehicle's lower thrust bound must sit below it (the thesis' platform flew only ≤ 45° roll).
  ApproachParams prm = small_grid();
  prm.limits.f_min_mps2 = 1.0;
  prm.limits.omega_max_radps = 30.0;
  for (double roll : {0.0, 15.0, 30.0, 45.0, 60.0, 75.0}) {
    for (double pitch : {0.0, 10.0, 20.0, 30.0}) {
      SCOPED_TRACE(testing::Message() << "roll " << roll << " pitch " << pitch);
      const GapPose gap = make_gap(roll, pitch);
      const TraverseTrajectory tr = plan_traverse(gap, TraverseParams{});
      ASSERT_TRUE(tr.ok);
      GapApproachPlanner planner(prm);
      const ApproachPlan& plan = planner.plan(hover_point(gap), gap, tr);
      ASSERT_TRUE(plan.ok);
      expect_ends_at_traverse_start(plan.prim, tr);
      EXPECT_EQ(check_inputs(plan.prim, prm.limits), Feasibility::Feasible);
      EXPECT_TRUE(check_position_halfspace(plan.prim, Eigen::Vector3d(0, 0, prm.ground_clearance_m),
                                           Eigen::Vector3d::UnitZ()));
      EXPECT_LT(plan.prim.velocity(0).norm(), 1e-12);  // starts at hover
    }
  }
}

TEST(GapApproach, DefaultLimitsHandleTheThesisRange) {
  // A.5.3: the experiments used roll ≤ 45°, pitch ≤ 30° with f_min = 5 m/s².
  const ApproachParams prm = small_grid();
  for (double roll : {0.0, 45.0}) {
    for (double pitch : {0.0, 30.0}) {
      const GapPose gap = make_gap(roll, pitch);
      const TraverseTrajectory tr = plan_traverse(gap, TraverseParams{});
      GapApproachPlanner planner(prm);
      EXPECT_TRUE(planner.plan(hover_point(gap), gap, tr).ok) << roll << " " << pitch;
    }
  }
}

TEST(GapApproach, VerticalGapNeedsZeroThrustAndIsRejected) {
  // Roll 90°: Π is vertical, ⟨g, e3⟩ = 0, the traverse is free fall. No primitive can end at zero
  // thrust with f ≥ f_min > 0 (and ‖j‖/f is unbounded there), so the planner must say so.
  const GapPose gap = make_gap(90, 0);
  const TraverseTrajectory tr = plan_traverse(gap, TraverseParams{});
  ASSERT_TRUE(tr.ok);
  EXPECT_NEAR(tr.thrust_mps2, 0.0, 1e-12);
  ApproachParams prm = small_grid();
  prm.limits.f_min_mps2 = 0.5;
  GapApproachPlanner planner(prm);
  EXPECT_FALSE(planner.plan(hover_point(gap), gap, tr).ok);
}

TEST(GapApproach, SelectedCandidateIsCheapestFeasible) {
  const GapPose gap = make_gap(30, 20);
  const TraverseTrajectory tr = plan_traverse(gap, TraverseParams{});
  const ApproachParams prm = small_grid();
  GapApproachPlanner planner(prm);
  const Eigen::Vector3d hover = hover_point(gap);
  const ApproachPlan plan = planner.plan(hover, gap, tr);
  ASSERT_TRUE(plan.ok);
  int n_feasible = 0, n_infeasible = 0, best = -1;
  double best_cost = 1e300;
  for (int i = 0; i < planner.n_candidates(); ++i) {
    const CandidateEval e = planner.evaluate_candidate(i, hover, gap, tr);
    if (!e.feasible) {
      ++n_infeasible;
      continue;
    }
    ++n_feasible;
    if (e.cost < best_cost) {
      best_cost = e.cost;
      best = i;
    }
  }
  EXPECT_GT(n_feasible, 0);
  EXPECT_GT(n_infeasible, 0);  // the test must be able to pick a wrong one
  EXPECT_EQ(plan.candidate, best);
  EXPECT_DOUBLE_EQ(plan.cost, best_cost);
  EXPECT_NEAR(plan.cost, plan.theta_rms_rad / prm.theta_bar_rad + plan.d0_m / prm.d_bar_m, 1e-12);
  EXPECT_NEAR(plan.d0_m, (gap.p_G - plan.prim.position(0)).norm(), 1e-12);
}

TEST(GapApproach, YawSamplesPointTheCameraAtTheGap) {
  const GapPose gap = make_gap(30, 10);
  const TraverseTrajectory tr = plan_traverse(gap, TraverseParams{});
  ApproachParams prm = small_grid();
  GapApproachPlanner planner(prm);
  const ApproachPlan& plan = planner.plan(hover_point(gap), gap, tr);
  ASSERT_TRUE(plan.ok);
  ASSERT_EQ(plan.n_samples, prm.n_samples);
  double sum_sq = 0.0;
  for (int j = 0; j < plan.n_samples; ++j) {
    const double t = plan.t_s[static_cast<size_t>(j)];
    const Eigen::Vector3d z_b = (plan.prim.acceleration(t) - kG).normalized();
    const Eigen::Vector3d d = gap.p_G - plan.prim.position(t);
    const Eigen::Matrix3d R_WB = attitude_from_thrust_and_yaw(z_b, plan.yaw_rad[static_cast<size_t>(j)]);
    const double angle = std::acos(std::clamp((R_WB * prm.camera_axis_B).dot(d.normalized()), -1.0, 1.0));
    EXPECT_NEAR(angle, min_camera_angle(d, z_b, 0.0), 1e-6);
    EXPECT_NEAR(planner.yaw_at(t), plan.yaw_rad[static_cast<size_t>(j)], 1e-9);
    sum_sq += angle * angle;
  }
  EXPECT_NEAR(plan.theta_rms_rad, std::sqrt(sum_sq / plan.n_samples), 1e-6);
}

TEST(GapApproach, ReplanReachesSameTraverseStateOrKeepsPreviousPlan) {
  const GapPose gap = make_gap(30, 10);
  const TraverseTrajectory tr = plan_traverse(gap, TraverseParams{});
  GapApproachPlanner planner(small_grid());
  const ApproachPlan first = planner.plan(hover_point(gap), gap, tr);
  ASSERT_TRUE(first.ok);
  // Perturbed state 40 % into the approach.
  const double t = 0.4 * first.prim.duration_s();
  AxisState3 now{first.prim.position(t) + Eigen::Vector3d(0.05, -0.03, 0.02), first.prim.velocity(t),
                 first.prim.acceleration(t)};
  const ReplanResult r = planner.replan(now, first.prim.duration_s() - t);
  ASSERT_TRUE(r.replanned);
  EXPECT_NEAR(r.duration_s, first.prim.duration_s() - t, 1e-12);  // the remaining time is tried first
  expect_ends_at_traverse_start(planner.current().prim, tr);
  EXPECT_LT((planner.current().prim.position(0) - now.p).norm(), 1e-12);
  // Too little time left: infeasible or undecidable, the previous trajectory stays.
  const MinJerkPrimitive kept = planner.current().prim;
  AxisState3 far{tr.p0 - 2.0 * tr.e2, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  const ReplanResult r2 = planner.replan(far, 0.1);
  EXPECT_FALSE(r2.replanned);
  EXPECT_NE(r2.last_check, Feasibility::Feasible);
  EXPECT_EQ(planner.current().prim.duration_s(), kept.duration_s());
  EXPECT_LT((planner.current().prim.position(0) - kept.position(0)).norm(), 1e-15);
  EXPECT_FALSE(planner.replan(now, 0.01).replanned);  // below replan_min_duration_s
}

}  // namespace
}  // namespace swiftlet::planning
