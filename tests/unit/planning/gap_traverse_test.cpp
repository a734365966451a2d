// SPDX-License-Identifier: Apache-2.0
#include "pipelines/planning/gap_traverse.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "core/msg/gravity.hpp"
#include "gap_test_util.hpp"

namespace swiftlet::planning {
namespace {

using test::make_gap;
const Eigen::Vector3d kG = gravity_W();

void expect_valid_traverse(const GapPose& gap, const TraverseParams& prm, const TraverseTrajectory& tr) {
  ASSERT_TRUE(tr.ok);
  const double g1 = tr.a.dot(tr.e1), g2 = tr.a.dot(tr.e2);
  EXPECT_LE(g1, 1e-12);                                   // sign of e1 chosen for A.4
  EXPECT_NEAR(tr.e1.dot(tr.e2.cross(tr.e3)), 1.0, 1e-12);  // right-handed
  EXPECT_NEAR(std::abs(tr.e2.dot(gap.R_G.col(2))), 1.0, 1e-12);
  EXPECT_NEAR(std::abs(tr.e3.dot(gap.R_G.col(1))), 1.0, 1e-12);
  // Passes the centre at t_c, orthogonally to the gap.
  EXPECT_LT((tr.position(tr.t_c) - gap.p_G).norm(), 1e-9);
  const Eigen::Vector3d vc = tr.velocity(tr.t_c);
  EXPECT_NEAR(vc.dot(tr.e1), 0.0, 1e-9);
  EXPECT_NEAR(vc.dot(tr.e3), 0.0, 1e-12);
  EXPECT_GT(vc.dot(tr.e2), 0.0);
  // Stays exactly in Π.
  for (int i = 0; i <= 50; ++i) {
    const double t = tr.t_exit_s * i / 50.0;
    EXPECT_NEAR((tr.position(t) - gap.p_G).dot(tr.e3), 0.0, 1e-12);
  }
  // Same distance along e2 before and after the gap; e2 progress monotone.
  EXPECT_NEAR((gap.p_G - tr.p0).dot(tr.e2), tr.d, 1e-12);
  EXPECT_NEAR((tr.position(tr.t_exit_s) - gap.p_G).dot(tr.e2), tr.d, 1e-9);
  for (int i = 0; i <= 50; ++i) EXPECT_GE(tr.velocity(tr.t_exit_s * i / 50.0).dot(tr.e2), -1e-9);
  if (std::abs(g2) < 1e-12) {
    EXPECT_NEAR(tr.t_exit_s, 2.0 * tr.t_c, 1e-9);
  }
  // Constraints of A.6 at the optimum.
  EXPECT_LE(tr.v0.norm(), prm.v0_max_mps + 1e-6);
  EXPECT_GE(tr.d, prm.d_min_m - 1e-12);
  EXPECT_NEAR(tr.l, -0.5 * g1 * tr.t_c * tr.t_c, 1e-12);  // A.4
  if (g1 < -1e-9) {
    EXPECT_NEAR(tr.t_c, std::sqrt(-2.0 * tr.l / g1), 1e-12);
  }
  // Thrust: specific force a − g along ±e3, magnitude |⟨g, e3⟩|.
  EXPECT_NEAR(tr.thrust_mps2, std::abs(kG.dot(tr.e3)), 1e-12);
  EXPECT_LT((tr.a - kG - tr.thrust_mps2 * tr.z_B).norm(), 1e-12);
  EXPECT_NEAR(std::abs(tr.z_B.dot(tr.e3)), 1.0, 1e-12);
}

// Independent check of A.6 optimality: no (d, t_c) with t_c 0.5 % shorter satisfies the constraints.
void expect_no_faster_feasible(const GapPose& gap, const TraverseParams& prm, const TraverseTrajectory& tr) {
  TraverseTrajectory probe = tr;
  const double t = tr.t_c * 0.995;
  for (int i = 0; i <= 4000; ++i) {
    const double d = prm.d_min_m + (prm.d_max_m - prm.d_min_m) * i / 4000.0;
    const bool posed = traverse_initial_conditions(gap, d, t, probe);
    const double g2 = tr.a.dot(tr.e2);
    const bool v2_start_ok = g2 < 0.0 || probe.v0.dot(tr.e2) >= 0.0;
    EXPECT_FALSE(posed && v2_start_ok && probe.v0.norm() <= prm.v0_max_mps) << "d " << d << " t " << t;
  }
}

TEST(GapTraverse, UprightGapIsAStraightLineAtFullSpeed) {
  const GapPose gap = make_gap(0, 0);
  const TraverseParams prm;
  const TraverseTrajectory tr = plan_traverse(gap, prm);
  expect_valid_traverse(gap, prm, tr);
  EXPECT_LT(tr.a.norm(), 1e-12);
  EXPECT_NEAR(tr.t_c, prm.d_min_m / prm.v0_max_mps, 1e-6);
  EXPECT_NEAR(tr.thrust_mps2, 9.81, 1e-12);
}

TEST(GapTraverse, SatisfiesGeometryAndIsOptimalOverRollPitchGrid) {
  const TraverseParams prm;
  for (double roll : {0.0, 15.0, 30.0, 45.0, 60.0, 75.0, 90.0}) {
    for (double pitch : {-30.0, -20.0, -10.0, 0.0, 10.0, 20.0, 30.0, 60.0, 90.0}) {
      SCOPED_TRACE(testing::Message() << "roll " << roll << " pitch " << pitch);
      const GapPose gap = make_gap(roll, pitch);
      const TraverseTrajectory tr = plan_traverse(gap, prm);
      expect_valid_traverse(gap, prm, tr);
      expect_no_faster_feasible(gap, prm, tr);
    }
  }
}

TEST(GapTraverse, UpwardTraverseMatchesSimulatedBallisticFlight) {
  // Pitched by −30°: e2 points 30° up, so g_Π,2 < 0 (the case the thesis omits).
  const GapPose gap = make_gap(30, -30);
  TraverseParams prm;
  prm.d_min_m = 0.6;  // longer traverse: gravity along e2 matters more...
  prm.v0_max_mps = 4.0;  // ...and climbing needs v0² ≥ 2|g_Π,2| d: 3 m/s would be infeasible
  const TraverseTrajectory tr = plan_traverse(gap, prm);
  ASSERT_TRUE(tr.ok);
  const double g2 = tr.a.dot(tr.e2);
  ASSERT_LT(g2, -3.0);
  expect_valid_traverse(gap, prm, tr);
  // Fly the vehicle model p̈ = g + f z_B with the traverse's constant thrust (not g_Π of A.5).
  Eigen::Vector3d p = tr.p0, v = tr.v0;
  const double dt = 1e-6;
  double t = 0.0, e2_prev = (p - gap.p_G).dot(tr.e2), t_cross = -1.0;
  while (t < tr.t_exit_s) {
    const Eigen::Vector3d acc = kG + tr.thrust_mps2 * tr.z_B;
    p += v * dt + 0.5 * acc * dt * dt;
    v += acc * dt;
    t += dt;
    const double e2 = (p - gap.p_G).dot(tr.e2);
    EXPECT_GT(e2, e2_prev);  // always moving forward through the gap
    if (e2_prev < 0.0 && e2 >= 0.0) {
      t_cross = t;
      EXPECT_LT((p - gap.p_G).norm(), 1e-4);  // through the centre
    }
    e2_prev = e2;
    EXPECT_NEAR((p - gap.p_G).dot(tr.e3), 0.0, 1e-9);
  }
  EXPECT_NEAR(t_cross, tr.t_c, 2e-6);
  EXPECT_NEAR(e2_prev, tr.d, 1e-5);
  EXPECT_GT(tr.t_exit_s, 2.0 * tr.t_c);  // decelerating along e2: the exit takes longer
  // Well-posedness bound of the derivation holds at the optimum.
  const double v2c = tr.velocity(tr.t_c).dot(tr.e2);
  EXPECT_GE(v2c * v2c, 2.0 * std::abs(g2) * tr.d);
}

TEST(GapTraverse, RejectsUpwardTraverseThatWouldFallBack) {
  const GapPose gap = make_gap(0, -30);
  TraverseTrajectory tr;
  traverse_plane(gap, kG, tr);
  ASSERT_LT(tr.a.dot(tr.e2), 0.0);
  // r = d / (|g2| t_c²/2) = 0.25 / 2.45 ≪ 3 + 2√2: the vehicle would not make it d past the gap.
  EXPECT_FALSE(traverse_initial_conditions(gap, 0.25, 1.0, tr));
  // r = 6 > 5.83: posed.
  const double g2 = -tr.a.dot(tr.e2);
  EXPECT_TRUE(traverse_initial_conditions(gap, 6.0 * 0.5 * g2 * 0.04, 0.2, tr));
  EXPECT_FALSE(traverse_initial_conditions(gap, 5.6 * 0.5 * g2 * 0.04, 0.2, tr));
}

TEST(GapTraverse, TightSpeedLimitFindsLongerTraverseOrFails) {
  const GapPose gap = make_gap(45, 0);
  TraverseParams prm;
  prm.v0_max_mps = 2.0;
  const TraverseTrajectory slow = plan_traverse(gap, prm);
  expect_valid_traverse(gap, prm, slow);
  expect_no_faster_feasible(gap, prm, slow);
  // With g_Π,2 = 0: ‖v0‖² = g1² t² + d²/t² ≥ 2|g1| d_min = 3.47 m²/s² > 1.5².
  prm.v0_max_mps = 1.5;
  EXPECT_FALSE(plan_traverse(gap, prm).ok);
}

}  // namespace
}  // namespace swiftlet::planning
