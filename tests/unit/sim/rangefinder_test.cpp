// SPDX-License-Identifier: Apache-2.0
// The downward rangefinder sees the pad top when over the (rotated) pad square and the ground
// elsewhere, through tilt; it samples at its rate, flags out-of-range readings, and reads ~0 when
// the landing gear touches.
#include "sim/rangefinder.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace swiftlet::sim {
namespace {

TEST(Rangefinder, SeesThePadOrTheGround) {
  PlatformState pad;
  pad.p_W = Eigen::Vector3d(2.0, 0.0, 0.4);
  pad.theta_rad = M_PI / 4;  // diamond seen from above
  const Eigen::Vector3d down(0, 0, -1);
  EXPECT_NEAR(ray_to_pad_or_ground({2.0, 0.0, 2.0}, down, &pad, 1.5, 0.0), 1.6, 1e-12);
  // 0.9 m off-centre along x: outside the axis-aligned half-size 0.75, inside the rotated one (1.06).
  EXPECT_NEAR(ray_to_pad_or_ground({2.9, 0.0, 2.0}, down, &pad, 1.5, 0.0), 1.6, 1e-12);
  EXPECT_NEAR(ray_to_pad_or_ground({2.8, 0.8, 2.0}, down, &pad, 1.5, 0.0), 2.0, 1e-12);
  EXPECT_NEAR(ray_to_pad_or_ground({2.0, 0.0, 2.0}, down, nullptr, 1.5, 0.0), 2.0, 1e-12);
  const Eigen::Vector3d tilted = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitY()) * down;
  EXPECT_NEAR(ray_to_pad_or_ground({-5.0, 0.0, 2.0}, tilted, &pad, 1.5, 0.0), 2.0 / std::cos(0.3), 1e-12);
  EXPECT_LT(ray_to_pad_or_ground({0, 0, 1}, Eigen::Vector3d(0, 0, 1), &pad, 1.5, 0.0), 0.0);
}

TEST(Rangefinder, SamplesAtItsRateAndReadsZeroOnTouchdown) {
  RangefinderParams p;
  p.sigma_m = 0.0;
  Rangefinder rf(p, 1);
  msg::RangeSample s;
  int n = 0;
  const Eigen::Vector3d p_WB(0, 0, p.mount_height_m - p.p_BR_m.z());  // gear on the ground
  for (int64_t t = 0; t < 1'000'000'000; t += 1'000'000) {
    if (rf.sample(t, p_WB, Eigen::Quaterniond::Identity(), nullptr, 1.5, s)) {
      ++n;
      EXPECT_TRUE(s.valid);
      EXPECT_NEAR(s.range_m, 0.0, 1e-12);
    }
  }
  EXPECT_EQ(n, 50);
  p.max_range_m = 5.0;
  Rangefinder far(p, 1);
  ASSERT_TRUE(far.sample(0, {0, 0, 8.0}, Eigen::Quaterniond::Identity(), nullptr, 1.5, s));
  EXPECT_FALSE(s.valid);
}

}  // namespace
}  // namespace swiftlet::sim
