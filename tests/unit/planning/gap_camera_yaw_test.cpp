// SPDX-License-Identifier: Apache-2.0
#include "pipelines/planning/gap_camera_yaw.hpp"

#include <cmath>
#include <array>
#include <random>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

namespace swiftlet::planning {
namespace {

Eigen::Vector3d random_unit(std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  return Eigen::Vector3d(n(rng), n(rng), n(rng)).normalized();
}

TEST(GapCameraYaw, ClosedFormMatchesBruteForceOnConstraintCircle) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0.2, 5.0);
  for (double k : {0.0, 0.3, -0.5, 0.9}) {
    for (int trial = 0; trial < 50; ++trial) {
      const Eigen::Vector3d z = random_unit(rng);
      const Eigen::Vector3d d = u(rng) * random_unit(rng);
      const Eigen::Vector3d x_star = optimal_optical_axis(d, z, k);
      EXPECT_NEAR(x_star.norm(), 1.0, 1e-12);
      EXPECT_NEAR(x_star.dot(z), k, 1e-12);
      // Parametrize the circle ‖x‖ = 1, ⟨x, z⟩ = k and maximize ⟨x, d⟩ on a fine grid.
      const Eigen::Vector3d u1 = z.unitOrthogonal(), u2 = z.cross(u1);
      double best = -1e9;
      for (int i = 0; i < 100000; ++i) {
        const double phi = 2.0 * M_PI * i / 100000.0;
        const Eigen::Vector3d x = k * z + std::sqrt(1.0 - k * k) * (std::cos(phi) * u1 + std::sin(phi) * u2);
        best = std::max(best, x.dot(d));
      }
      EXPECT_GE(x_star.dot(d), best - 1e-12);
      EXPECT_LT(x_star.dot(d) - best, 1e-8 * d.norm());
      EXPECT_NEAR(min_camera_angle(d, z, k), std::acos(std::clamp(best / d.norm(), -1.0, 1.0)), 1e-4);
    }
  }
}

TEST(GapCameraYaw, AlignedCaseHasZeroAngle) {
  const Eigen::Vector3d z(0.0, 0.0, 1.0);
  EXPECT_NEAR(min_camera_angle(Eigen::Vector3d(3.0, 0.0, 0.0), z, 0.0), 0.0, 1e-7);
  const double k = std::sin(0.3);
  EXPECT_NEAR(min_camera_angle(Eigen::Vector3d(std::cos(0.3), 0.0, std::sin(0.3)), z, k), 0.0, 1e-7);
  EXPECT_NEAR(min_camera_angle(Eigen::Vector3d(0.0, 0.0, 2.0), z, 0.0), M_PI / 2, 1e-12);
}

TEST(GapCameraYaw, YawPutsMountedCameraOnTheOptimalAxis) {
  std::mt19937_64 rng(5);
  const std::array<Eigen::Vector3d, 3> mounts = {Eigen::Vector3d::UnitX(),
                                                 Eigen::Vector3d(std::cos(0.4), 0.0, -std::sin(0.4)),
                                                 Eigen::Vector3d(0.6, 0.6, 0.2).normalized()};
  for (const Eigen::Vector3d& r3_B : mounts) {
    for (int trial = 0; trial < 200; ++trial) {
      Eigen::Vector3d z = random_unit(rng);
      if (z.z() < 0.2) z.z() = 0.2 + std::abs(z.z());
      z.normalize();
      const Eigen::Vector3d d = 3.0 * random_unit(rng);
      const double yaw = camera_yaw(d, z, r3_B);
      const Eigen::Matrix3d R_WB = attitude_from_thrust_and_yaw(z, yaw);
      EXPECT_NEAR((R_WB.transpose() * R_WB - Eigen::Matrix3d::Identity()).norm(), 0.0, 1e-12);
      const Eigen::Vector3d r3_W = R_WB * r3_B;
      EXPECT_LT((r3_W - optimal_optical_axis(d, z, r3_B.z())).norm(), 1e-9);
    }
  }
}

}  // namespace
}  // namespace swiftlet::planning
