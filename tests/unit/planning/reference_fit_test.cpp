// SPDX-License-Identifier: Apache-2.0
// fit_quintic_segment: exact on quintics, ~mm on a 3 m/s circle over the PAMPC preview window;
// RestToRestProfile: continuous speed, rest at both ends, the requested length.
#include <gtest/gtest.h>

#include <cmath>

#include "core/msg/reference_sampling.hpp"
#include "core/msg/time.hpp"
#include "pipelines/mission/reference_building.hpp"

namespace swiftlet::mission {
namespace {

TEST(FitQuinticSegment, ReproducesAQuinticExactly) {
  Eigen::Matrix<double, 3, 6> c;
  c << 1.0, -2.0, 0.5, 0.3, -0.1, 0.02,  //
      0.0, 1.0, 0.0, -0.4, 0.05, 0.01,   //
      1.5, 0.0, -0.2, 0.0, 0.0, 0.003;
  const auto poly = [&](double t) {
    Eigen::Vector3d p = Eigen::Vector3d::Zero();
    for (int k = 5; k >= 0; --k) p = p * t + c.col(k);
    return p;
  };
  const int64_t t0 = 7'000'000'000;
  const msg::ReferenceSegment seg = fit_quintic_segment(poly, t0, 2.2);
  EXPECT_EQ(seg.t0_ns, t0);
  EXPECT_EQ(seg.duration_s, 2.2);
  EXPECT_TRUE(seg.armed);
  EXPECT_LT((seg.coeffs - c).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(FitQuinticSegment, CircleAtThreeMetresPerSecondFitsToMillimetres) {
  const double r = 2.0, v = 3.0, w = v / r, T = 2.2;
  const auto circle = [&](double t) { return Eigen::Vector3d(r * std::cos(w * t), r * std::sin(w * t), 1.5); };
  const msg::ReferenceSegment seg = fit_quintic_segment(circle, 0, T);
  double max_p = 0.0, max_v = 0.0, max_a = 0.0;
  for (int i = 0; i <= 220; ++i) {
    const double t = T * i / 220.0;
    const msg::ReferenceState s = msg::sample(seg, s_to_ns(t));
    max_p = std::max(max_p, (s.p_W - circle(t)).norm());
    max_v = std::max(max_v, (s.v_W - v * Eigen::Vector3d(-std::sin(w * t), std::cos(w * t), 0.0)).norm());
    max_a = std::max(max_a, (s.a_W + w * w * Eigen::Vector3d(circle(t).x(), circle(t).y(), 0.0)).norm());
  }
  RecordProperty("max_pos_err_mm", std::to_string(max_p * 1e3));
  RecordProperty("max_vel_err_mmps", std::to_string(max_v * 1e3));
  // The arc spans 3.3 rad; a degree-5 Chebyshev fit leaves ~r·h⁶/(2⁵·6!) with h = 1.65 rad.
  EXPECT_LT(max_p, 3e-3);
  EXPECT_GT(max_p, 1e-5);  // a quintic cannot be a circle: a zero error would mean no fit
  EXPECT_LT(max_v, 0.06);  // of 3 m/s; largest at the window's ends
  EXPECT_LT(max_a, 0.6);   // of the 4.5 m/s² centripetal acceleration
}

TEST(RestToRestProfile, RampsCruisesAndStopsAtTheLength) {
  const RestToRestProfile prof{3.0, 1.5, 12.0};
  EXPECT_DOUBLE_EQ(prof.duration_s(), 12.0 / 3.0 + 1.5);
  EXPECT_EQ(prof.arc_m(-1.0), 0.0);
  EXPECT_EQ(prof.arc_m(0.0), 0.0);
  EXPECT_DOUBLE_EQ(prof.arc_m(prof.duration_s()), 12.0);
  EXPECT_DOUBLE_EQ(prof.arc_m(100.0), 12.0);
  EXPECT_NEAR(prof.arc_m(1.5), 0.5 * 3.0 * 1.5, 1e-12);  // a ramp covers v·ramp/2
  const double h = 1e-4;
  double prev_speed = 0.0, max_dspeed = 0.0;
  for (double t = h; t < prof.duration_s() - h; t += 0.01) {
    const double speed = (prof.arc_m(t + h) - prof.arc_m(t - h)) / (2 * h);
    EXPECT_LE(speed, 3.0 + 1e-6);
    EXPECT_GE(speed, -1e-9);
    if (t > 2 * h) max_dspeed = std::max(max_dspeed, std::abs(speed - prev_speed));
    prev_speed = speed;
  }
  EXPECT_LT(max_dspeed, 0.05);  // continuous: peak acceleration 15/8·v/ramp = 3.75 m/s² → 0.0375 per 10 ms
  EXPECT_NEAR((prof.arc_m(3.0 + h) - prof.arc_m(3.0 - h)) / (2 * h), 3.0, 1e-6);  // cruising
}

}  // namespace
}  // namespace swiftlet::mission
