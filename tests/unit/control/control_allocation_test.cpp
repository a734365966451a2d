// SPDX-License-Identifier: Apache-2.0
#include "pipelines/control/control_allocation.hpp"

#include <random>

#include <gtest/gtest.h>

#include "core/msg/gravity.hpp"
#include "pipelines/control/morphology_model.hpp"
#include "test_vehicle.hpp"

namespace swiftlet::control {
namespace {

class AllocationTest : public ::testing::TestWithParam<std::array<double, 4>> {
 protected:
  void SetUp() override {
    vehicle_ = test::foldable_vehicle();
    vehicle_.f_min_N = 0.1;
    model_ = compute_morphology(vehicle_, GetParam());
    ASSERT_TRUE(alloc_.set_model(model_.allocation, vehicle_.f_min_N, vehicle_.f_max_N));
  }
  Eigen::Vector4d wrench(const Eigen::Vector4d& f) const { return model_.allocation * f; }
  bool within_limits(const Eigen::Vector4d& f) const {
    return (f.array() >= vehicle_.f_min_N - 1e-12).all() &&
           (f.array() <= vehicle_.f_max_N + 1e-12).all();
  }

  msg::VehicleDescription vehicle_;
  MorphologyModel model_;
  ControlAllocation alloc_;
};

TEST_P(AllocationTest, RoundTripForFeasibleWrenches) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(vehicle_.f_min_N, vehicle_.f_max_N);
  for (int n = 0; n < 500; ++n) {
    const Eigen::Vector4d f(u(rng), u(rng), u(rng), u(rng));
    const Eigen::Vector4d w = wrench(f);
    const AllocationResult r = alloc_.solve(w(0), w.tail<3>());
    ASSERT_FALSE(r.saturated);
    EXPECT_DOUBLE_EQ(r.yaw_scale, 1.0);
    EXPECT_LT((r.f_N - f).norm(), 1e-9);
    EXPECT_LT((wrench(r.f_N) - w).norm(), 1e-9);
  }
}

TEST_P(AllocationTest, SacrificesOnlyYawWhenOnlyYawIsInfeasible) {
  // Hover thrust with moderate roll/pitch is feasible; a huge yaw torque is not.
  const double T = model_.mass_kg * kGravity_mps2;
  const Eigen::Vector3d tau(0.02, -0.015, 0.5);
  const AllocationResult r = alloc_.solve(T, tau);
  EXPECT_TRUE(r.saturated);
  EXPECT_GT(r.yaw_scale, 0.0);
  EXPECT_LT(r.yaw_scale, 1.0);
  EXPECT_DOUBLE_EQ(r.thrust_shift_N, 0.0);
  const Eigen::Vector4d w = wrench(r.f_N);
  EXPECT_NEAR(w(0), T, 1e-9);
  EXPECT_NEAR(w(1), tau.x(), 1e-9);
  EXPECT_NEAR(w(2), tau.y(), 1e-9);
  EXPECT_NEAR(w(3), r.yaw_scale * tau.z(), 1e-9);
  EXPECT_TRUE(within_limits(r.f_N));
  // Largest feasible yaw: at least one rotor sits on a limit.
  const double to_limit = std::min((r.f_N.array() - vehicle_.f_min_N).abs().minCoeff(),
                                   (r.f_N.array() - vehicle_.f_max_N).abs().minCoeff());
  EXPECT_LT(to_limit, 1e-9);
}

TEST_P(AllocationTest, ShiftsThrustToKeepRollPitch) {
  // Near-maximum thrust plus a roll torque: infeasible at this thrust, feasible lower.
  const double T = 4.0 * vehicle_.f_max_N - 0.2;
  const Eigen::Vector3d tau(0.08, 0.0, 0.01);
  const AllocationResult r = alloc_.solve(T, tau);
  EXPECT_TRUE(r.saturated);
  EXPECT_DOUBLE_EQ(r.yaw_scale, 0.0);
  EXPECT_LT(r.thrust_shift_N, 0.0);
  EXPECT_DOUBLE_EQ(r.roll_pitch_scale, 1.0);
  const Eigen::Vector4d w = wrench(r.f_N);
  EXPECT_NEAR(w(1), tau.x(), 1e-9);
  EXPECT_NEAR(w(2), tau.y(), 1e-9);
  EXPECT_NEAR(w(0), T + r.thrust_shift_N, 1e-9);
  EXPECT_TRUE(within_limits(r.f_N));
}

TEST_P(AllocationTest, ScalesRollPitchOnlyWhenNoThrustFits) {
  const double T = model_.mass_kg * kGravity_mps2;
  const Eigen::Vector3d tau(3.0, -2.0, 0.0);  // far beyond any arm's authority
  const AllocationResult r = alloc_.solve(T, tau);
  EXPECT_TRUE(r.saturated);
  EXPECT_GT(r.roll_pitch_scale, 0.0);
  EXPECT_LT(r.roll_pitch_scale, 1.0);
  const Eigen::Vector4d w = wrench(r.f_N);
  // Direction of the roll/pitch torque is kept.
  EXPECT_NEAR(w(1) / w(2), tau.x() / tau.y(), 1e-6);
  EXPECT_TRUE(within_limits(r.f_N));
}

TEST_P(AllocationTest, NeverLeavesTheLimits) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> thrust(-5.0, 25.0);
  std::uniform_real_distribution<double> torque(-1.0, 1.0);
  for (int n = 0; n < 2000; ++n) {
    const AllocationResult r =
        alloc_.solve(thrust(rng), Eigen::Vector3d(torque(rng), torque(rng), torque(rng)));
    ASSERT_TRUE(r.f_N.allFinite());
    ASSERT_TRUE(within_limits(r.f_N)) << r.f_N.transpose();
  }
  const AllocationResult nan = alloc_.solve(std::nan(""), Eigen::Vector3d::Zero());
  EXPECT_TRUE(nan.saturated);
  EXPECT_TRUE(within_limits(nan.f_N));
}

INSTANTIATE_TEST_SUITE_P(Morphologies, AllocationTest,
                         ::testing::Values(test::kThetaX, test::kThetaH, test::kThetaO,
                                           test::kThetaT,
                                           std::array<double, 4>{0.5, 1.2, 0.9, 0.3}));

TEST(ControlAllocation, RejectsSingularModel) {
  ControlAllocation alloc;
  Eigen::Matrix4d A = Eigen::Matrix4d::Ones();
  EXPECT_FALSE(alloc.set_model(A, 0.0, 4.0));
  EXPECT_FALSE(alloc.set_model(Eigen::Matrix4d::Identity(), 4.0, 1.0));
}

}  // namespace
}  // namespace swiftlet::control
