// SPDX-License-Identifier: Apache-2.0
// The avoidance path (D.3.2) allocates nothing: an MVEE fit of the six D.12 points, a
// point-to-ellipsoid distance and a potential-field step with three obstacles, counted by this
// binary's operator new.
#include <gtest/gtest.h>

#include <array>
#include <atomic>
#include <cstdlib>
#include <new>

#include "../../support/count_allocations.hpp"
#include "core/msg/time.hpp"
#include "pipelines/planning/min_volume_ellipsoid.hpp"
#include "pipelines/planning/obstacle_avoidance.hpp"
#include "pipelines/planning/potential_field.hpp"


namespace swiftlet::planning {
namespace {

TEST(AvoidanceNoAlloc, FitDistanceAndStepAllocateNothing) {
  std::array<Obstacle, 3> obstacles;
  PotentialField field(PotentialFieldParams{});
  PotentialFieldInput in;
  in.p_WB = Eigen::Vector3d(0, 0, 1.5);
  in.p_goal_W = Eigen::Vector3d(5, 0, 1.5);
  const long before = ::swiftlet::testing::allocations();
  double sink = 0.0;
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector3d c(1.5 + 0.3 * k, 0.2 * k - 0.2, 1.6);
    const double r = 0.1;
    const std::array<Eigen::Vector3d, 6> pts = {c + Eigen::Vector3d(0, r, r),  c + Eigen::Vector3d(0, -r, r),
                                                c + Eigen::Vector3d(0, r, -r), c + Eigen::Vector3d(0, -r, -r),
                                                c + Eigen::Vector3d(r, 0, 0),  c + Eigen::Vector3d(-r, 0, 0)};
    obstacles[static_cast<size_t>(k)] = Obstacle{min_volume_ellipsoid(pts).ellipsoid, Eigen::Vector3d(-6, 0, 0), 0.0};
    sink += closest_point(obstacles[static_cast<size_t>(k)].ellipsoid, in.p_WB).distance_m;
  }
  in.obstacles = obstacles;
  const PotentialFieldOutput out = field.step(in, 1e-3);
  const long after = ::swiftlet::testing::allocations();
  EXPECT_EQ(after - before, 0);
  EXPECT_GT(sink, 0.0);
  EXPECT_GT(out.F_r_W.norm(), 0.0);  // the step did real work
}

// The whole pipeline the dodge task runs per detection: three balls tracked at 1 kHz, through the
// potential field and through App. C's side-step. (Plain tests, not TEST_P: GCC 12 flags the
// replaced operator delete inlined into gtest's parameter registry, -Wmismatched-new-delete.)
void steady_detections_allocate_nothing(ObstacleAvoidanceParams::Method method) {
  ObstacleAvoidanceParams params;
  params.method = method;
  ObstacleAvoidance avoidance{params};
  std::array<ObstacleInW, 3> seen;
  double sink = 0.0;
  auto frame = [&](int k) {
    const int64_t t = k * kNsPerMs;
    for (size_t i = 0; i < seen.size(); ++i) {
      const Eigen::Vector3d c(3.0 - 0.007 * k, 0.5 * static_cast<double>(i) - 0.5, 1.5);
      seen[i].p_W = c;
      for (int j = 0; j < 6; ++j) seen[i].points_W[static_cast<size_t>(j)] = c + 0.1 * Eigen::Vector3d::Unit(j / 2) * (j % 2 ? 1 : -1);
    }
    avoidance.add_detection(t, seen);
    AvoidanceInput in;
    in.t_ns = t;
    in.p_WB = in.p_ref_W = Eigen::Vector3d(0, 0, 1.5);
    in.v_WB = Eigen::Vector3d(2, 0, 0);
    const AvoidanceOutput out = avoidance.step(in);
    sink += out.v_cmd_W.norm() + out.reference.a_W.norm();
  };
  for (int k = 1; k <= 10; ++k) frame(k);
  const long before = ::swiftlet::testing::allocations();
  for (int k = 11; k <= 200; ++k) frame(k);
  EXPECT_EQ(::swiftlet::testing::allocations() - before, 0);
  EXPECT_GT(sink, 0.0);
  if (method == ObstacleAvoidanceParams::Method::Evade) {
    EXPECT_TRUE(avoidance.evasion().manoeuvring());
  }
}

TEST(AvoidanceNoAlloc, SteadyDetectionsThroughTheFieldAllocateNothing) {
  steady_detections_allocate_nothing(ObstacleAvoidanceParams::Method::Field);
}
TEST(AvoidanceNoAlloc, SteadyDetectionsThroughTheSideStepAllocateNothing) {
  steady_detections_allocate_nothing(ObstacleAvoidanceParams::Method::Evade);
}

}  // namespace
}  // namespace swiftlet::planning
