// SPDX-License-Identifier: Apache-2.0
// Candidate planner of F.2.4: selection among feasible candidates, ground and input rejection,
// the replace-only-if-the-end-moved rule, and a closed-loop chase: following the selected
// primitive and replanning at 50 Hz brings the vehicle above a platform circling at 4.2 m/s.
#include "pipelines/planning/landing_planner.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace swiftlet::planning {
namespace {

TEST(LandingPlanner, PicksTheCheapestFeasibleCandidateAndEndsOnTheTarget) {
  LandingPlanner planner(LandingPlannerParams{});
  AxisState3 from;
  from.p = Eigen::Vector3d(0, 0, 3);
  const auto target = [](double t) {
    TargetState s;
    s.p = Eigen::Vector3d(5.0 + 2.0 * t, 1.0, 1.0);
    s.v = Eigen::Vector3d(2.0, 0.0, 0.0);
    return s;
  };
  LandingPlanStats st;
  const auto best = planner.plan(from, target, &st);
  ASSERT_TRUE(best.has_value());
  const double T = best->primitive.duration_s();
  EXPECT_NEAR(T, planner.duration(best->index), 1e-12);
  EXPECT_LT((best->primitive.position(T) - target(T).p).norm(), 1e-9);
  EXPECT_LT((best->primitive.velocity(T) - target(T).v).norm(), 1e-9);
  // No feasible candidate is cheaper.
  for (int k = 0; k < planner.params().n_candidates; ++k) {
    AxisState3 to;
    to.p = target(planner.duration(k)).p;
    to.v = target(planner.duration(k)).v;
    const MinJerkPrimitive prim(from, to, planner.duration(k));
    const bool ok = check_inputs(prim, planner.params().limits) == Feasibility::Feasible &&
                    check_position_halfspace(prim, Eigen::Vector3d(0, 0, 0.2), Eigen::Vector3d::UnitZ());
    if (ok) {
      EXPECT_GE(prim.jerk_cost(), best->cost - 1e-9) << k;
    }
  }
}

TEST(LandingPlanner, RejectsCandidatesThroughTheGroundOrBeyondTheInputs) {
  LandingPlannerParams p;
  p.limits.f_max_mps2 = 10.5;  // barely above hover: fast candidates are infeasible
  LandingPlanner planner(p);
  AxisState3 from;
  from.p = Eigen::Vector3d(0, 0, 2);
  const auto far = [](double) {
    TargetState s;
    s.p = Eigen::Vector3d(30, 0, 2);
    return s;
  };
  LandingPlanStats st;
  EXPECT_FALSE(planner.plan(from, far, &st).has_value());
  EXPECT_GT(st.rejected_inputs, 0);
  LandingPlanner ground(LandingPlannerParams{});
  const auto below = [](double) {
    TargetState s;
    s.p = Eigen::Vector3d(1, 0, 0.1);  // under the 0.2 m ground margin
    return s;
  };
  EXPECT_FALSE(ground.plan(from, below, &st).has_value());
  EXPECT_GT(st.rejected_ground, 0);
}

TEST(LandingPlanner, ReplacesTheExecutingCandidateOnlyIfItsEndMoved) {
  LandingPlanner planner(LandingPlannerParams{});
  LandingCandidate a, b;
  a.end_p = Eigen::Vector3d(1, 1, 1);
  b.end_p = a.end_p + Eigen::Vector3d(0.1, 0, 0);
  EXPECT_FALSE(planner.should_replace(a, b));
  b.end_p = a.end_p + Eigen::Vector3d(0.3, 0, 0);
  EXPECT_TRUE(planner.should_replace(a, b));
}

// The vehicle flies the executing primitive exactly; every 20 ms the planner replans towards
// the platform (circle, r = 8 m, 4.2 m/s) 1.5 m above it.
TEST(LandingPlanner, ClosedLoopChaseEndsAboveACirclingPlatform) {
  LandingPlanner planner(LandingPlannerParams{});
  const double r = 8.0, v = 4.2, w = v / r;
  const auto platform = [&](double t) {
    TargetState s;
    s.p = Eigen::Vector3d(r * std::cos(w * t), r * std::sin(w * t), 1.5);
    s.v = Eigen::Vector3d(-v * std::sin(w * t), v * std::cos(w * t), 0.0);
    s.a = -w * w * Eigen::Vector3d(r * std::cos(w * t), r * std::sin(w * t), 0.0);
    return s;
  };
  AxisState3 x;
  x.p = Eigen::Vector3d(-5, -5, 3);
  std::optional<LandingCandidate> exec;
  double t_exec0 = 0.0;
  int replaced = 0;
  const double dt = 0.02;
  for (double t = 0.0; t < 15.0; t += dt) {
    const auto fresh = planner.plan(x, [&](double tau) { return platform(t + tau); });
    if (fresh && (!exec || planner.should_replace(*exec, *fresh))) {
      exec = fresh;
      t_exec0 = t;
      ++replaced;
    }
    ASSERT_TRUE(exec.has_value()) << "t " << t;
    const double tau = std::min(t + dt - t_exec0, exec->primitive.duration_s());
    x.p = exec->primitive.position(tau);
    x.v = exec->primitive.velocity(tau);
    x.a = exec->primitive.acceleration(tau);
  }
  const TargetState end = platform(15.0);
  RecordProperty("chase_pos_err_m", std::to_string((x.p - end.p).norm()));
  RecordProperty("chase_replans", std::to_string(replaced));
  EXPECT_LT((x.p - end.p).norm(), 0.3);
  EXPECT_LT((x.v - end.v).norm(), 0.5);
  EXPECT_LT(replaced, 700);  // the end-point rule keeps many ticks on the executing plan (485 measured)
}

// The tilt limit keeps the pad in the down camera's view; when no candidate meets it (a pad
// racing away), the planner still closes in, with the candidate that needs the least tilt.
TEST(LandingPlanner, TiltLimitPrefersGentleCandidatesAndFallsBackToTheLeastTilt) {
  AxisState3 from;
  from.p = Eigen::Vector3d(0, 0, 4);
  const auto target = [](double t) {
    TargetState s;
    s.p = Eigen::Vector3d(3.0 + 4.2 * t, 0.0, 2.0);
    s.v = Eigen::Vector3d(4.2, 0.0, 0.0);
    return s;
  };
  LandingPlannerParams p;
  p.horizon_s = 4.0;
  p.max_tilt_deg = 30.0;
  const auto ok = LandingPlanner(p).plan(from, target);
  ASSERT_TRUE(ok.has_value());
  EXPECT_TRUE(ok->within_tilt);
  EXPECT_LE(ok->max_tilt_rad, 30.0 * M_PI / 180.0);
  EXPECT_NEAR(ok->max_tilt_rad, max_tilt(ok->primitive), 1e-12);

  p.max_tilt_deg = 2.0;  // nothing catches a 4.2 m/s pad within 4 s at 2 degrees
  LandingPlanStats st;
  const LandingPlanner strict(p);
  const auto fallback = strict.plan(from, target, &st);
  ASSERT_TRUE(fallback.has_value());
  EXPECT_FALSE(fallback->within_tilt);
  EXPECT_EQ(st.feasible, 0);
  EXPECT_GT(st.rejected_tilt, 0);
  EXPECT_EQ(st.rejected_tilt + st.rejected_inputs + st.rejected_ground, p.n_candidates);
  for (int k = 0; k < p.n_candidates; ++k) {  // the least tilt among the input-feasible ones
    AxisState3 to;
    to.p = target(strict.duration(k)).p;
    to.v = target(strict.duration(k)).v;
    const MinJerkPrimitive prim(from, to, strict.duration(k));
    if (check_inputs(prim, p.limits) != Feasibility::Feasible) continue;
    EXPECT_GE(max_tilt(prim), fallback->max_tilt_rad - 1e-12) << k;
  }
}

// Urgency shortens the chosen candidate (time weight) and stretches the horizon it samples.
TEST(LandingPlanner, UrgencyWeighsTimeAndSetsTheHorizon) {
  LandingPlannerParams p;
  p.horizon_s = 5.0;
  p.near_horizon_s = 2.0;
  p.time_weight = 2000.0;
  const LandingPlanner planner(p);
  EXPECT_NEAR(planner.duration(p.n_candidates - 1, 1.0), 5.0, 1e-12);
  EXPECT_NEAR(planner.duration(p.n_candidates - 1, 0.0), 2.0, 1e-12);
  AxisState3 from;
  from.p = Eigen::Vector3d(0, 0, 4);
  const auto target = [](double t) {
    TargetState s;
    s.p = Eigen::Vector3d(6.0 + 2.0 * t, 0.0, 2.0);
    s.v = Eigen::Vector3d(2.0, 0.0, 0.0);
    return s;
  };
  const auto calm = planner.plan(from, target, nullptr, 0.0);
  const auto urgent = planner.plan(from, target, nullptr, 1.0);
  ASSERT_TRUE(calm && urgent);
  EXPECT_NEAR(calm->primitive.duration_s(), 2.0, 1e-12);  // no time weight: the longest, gentlest
  EXPECT_LT(urgent->primitive.duration_s(), 5.0);          // weighted: shorter than the horizon
}

}  // namespace
}  // namespace swiftlet::planning
