// SPDX-License-Identifier: Apache-2.0
// The `morphology` key (morphologies.hpp): names, angles in degrees, random draws that hover, and
// one clear error for anything else.
#include <numbers>

#include <gtest/gtest.h>

#include <Eigen/LU>

#include "core/msg/gravity.hpp"
#include "pipelines/control/morphologies.hpp"
#include "pipelines/control/morphology_model.hpp"
#include "test_vehicle.hpp"

namespace swiftlet::control {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

TEST(Morphologies, NamesAndAnglesParse) {
  const msg::VehicleDescription v = test::foldable_vehicle();
  MorphologySpec spec;
  std::string error;
  ASSERT_TRUE(parse_morphology("H", v, spec, error)) << error;
  EXPECT_FALSE(spec.random);
  EXPECT_EQ(spec.theta_rad, (std::array<double, 4>{0.0, std::numbers::pi / 2, 0.0, std::numbers::pi / 2}));
  ASSERT_TRUE(parse_morphology(" 10, 20.5,30,180 ", v, spec, error)) << error;
  EXPECT_NEAR(spec.theta_rad[1], 20.5 * kDeg, 1e-15);
  EXPECT_NEAR(spec.theta_rad[3], std::numbers::pi, 1e-15);
  ASSERT_TRUE(parse_morphology("random", v, spec, error));
  EXPECT_TRUE(spec.random);
}

TEST(Morphologies, AnythingElseIsOneClearError) {
  const msg::VehicleDescription v = test::foldable_vehicle();
  MorphologySpec spec;
  for (const char* bad : {"", "Y", "x", "10,20,30", "10,20,30,40,50", "10,,30,40", "a,b,c,d", "10,20,30,181", "-5,0,0,0"}) {
    std::string error;
    EXPECT_FALSE(parse_morphology(bad, v, spec, error)) << bad;
    EXPECT_FALSE(error.empty()) << bad;
  }
}

TEST(Morphologies, FormattedAnglesParseBackExactly) {
  const msg::VehicleDescription v = test::foldable_vehicle();
  const std::array<double, 4> theta{0.123456789012345, 1.0, 3.0, std::numbers::pi / 7};
  MorphologySpec spec;
  std::string error;
  ASSERT_TRUE(parse_morphology(format_morphology_deg(theta), v, spec, error)) << error;
  for (size_t i = 0; i < 4; ++i) EXPECT_NEAR(spec.theta_rad[i], theta[i], 1e-15);
}

TEST(Morphologies, RandomDrawsAreSeededWithinRangeAndHover) {
  msg::VehicleDescription v = test::foldable_vehicle();
  v.f_min_N = 0.05;
  const auto a = random_morphology(v, 11);
  const auto b = random_morphology(v, 11);
  const auto c = random_morphology(v, 12);
  ASSERT_TRUE(a && b && c);
  EXPECT_EQ(*a, *b);
  EXPECT_NE(*a, *c);
  for (uint64_t seed = 0; seed < 50; ++seed) {
    const auto theta = random_morphology(v, seed);
    ASSERT_TRUE(theta) << seed;
    const MorphologyModel m = compute_morphology(v, *theta);
    const Eigen::Vector4d f = m.allocation.inverse() * Eigen::Vector4d(m.mass_kg * kGravity_mps2, 0, 0, 0);
    for (int i = 0; i < 4; ++i) {
      EXPECT_GE((*theta)[static_cast<size_t>(i)], v.theta_min_rad);
      EXPECT_LE((*theta)[static_cast<size_t>(i)], v.theta_max_rad);
      EXPECT_GE(f(i), v.f_min_N) << seed;
      EXPECT_LE(f(i), 0.7 * v.f_max_N) << seed;
    }
  }
}

}  // namespace
}  // namespace swiftlet::control
