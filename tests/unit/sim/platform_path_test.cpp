// SPDX-License-Identifier: Apache-2.0
// The platform's ground vehicle moves as F.2 says: constant speed along its heading (the
// non-holonomic constraint), θ' = u_1 matching the position's turning, continuous paths, and
// each path's geometry (line, circle radius, figure-eight back at its start after two lobes).
#include "sim/platform_path.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace swiftlet::sim {
namespace {

void check_kinematics(const PlatformParams& p) {
  const PlatformPath path(p);
  const double h = 1e-5;
  for (double t = 0.0; t < 40.0; t += 0.37) {
    const PlatformState s = path.at(t);
    const Eigen::Vector3d v_fd = (path.at(t + h).p_W - path.at(t - h).p_W) / (2 * h);
    if (t > h) {
      EXPECT_LT((v_fd - s.v_W).norm(), 1e-4) << "t " << t;
      const double dth = (path.at(t + h).theta_rad - path.at(t - h).theta_rad) / (2 * h);
      EXPECT_NEAR(dth, s.omega_radps, 1e-4) << "t " << t;
    }
    EXPECT_NEAR(s.v_W.norm(), p.speed_mps, 1e-12);
    EXPECT_NEAR(s.v_W.x(), p.speed_mps * std::cos(s.theta_rad), 1e-12);  // velocity along heading
    EXPECT_NEAR(s.p_W.z(), p.start_W.z() + p.pad_height_m, 1e-12);
  }
}

TEST(PlatformPath, EachPathIsNonHolonomicAtConstantSpeed) {
  for (auto path : {PlatformParams::Path::Line, PlatformParams::Path::Circle, PlatformParams::Path::Figure8}) {
    PlatformParams p;
    p.path = path;
    p.speed_mps = 4.2;
    check_kinematics(p);
  }
}

TEST(PlatformPath, Geometry) {
  PlatformParams p;
  p.speed_mps = 2.0;
  p.start_W = Eigen::Vector3d(1, 2, 0);
  p.heading_deg = 0.0;
  EXPECT_LT((PlatformPath(p).at(3.0).p_W.head<2>() - Eigen::Vector2d(7, 2)).norm(), 1e-12);
  p.path = PlatformParams::Path::Circle;
  const Eigen::Vector2d centre(1, 2 + p.radius_m);  // left of the direction of travel
  for (double t = 0; t < 30; t += 1.1) EXPECT_NEAR((PlatformPath(p).at(t).p_W.head<2>() - centre).norm(), p.radius_m, 1e-9);
  p.path = PlatformParams::Path::Figure8;
  const double lap_s = 2 * std::numbers::pi * p.radius_m / p.speed_mps;
  const PlatformPath eight(p);
  EXPECT_LT((eight.at(lap_s).p_W - eight.at(0).p_W).norm(), 1e-9);      // back at the crossing
  EXPECT_LT((eight.at(2 * lap_s).p_W - eight.at(0).p_W).norm(), 1e-9);  // and after the second lobe
  EXPECT_GT(eight.at(0.5 * lap_s).p_W.y(), 2.0 + p.radius_m);           // first lobe left …
  EXPECT_LT(eight.at(1.5 * lap_s).p_W.y(), 2.0 - p.radius_m);           // … second lobe right
}

}  // namespace
}  // namespace swiftlet::sim
