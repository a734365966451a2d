// SPDX-License-Identifier: Apache-2.0
// Automatic morphology selection (morphology_selection.hpp) on the foldable vehicle's geometry:
// a wide gap keeps the current morphology, a narrow window takes H, a small ceiling hole O, the
// smallest change wins, and a gap nothing fits says so.
#include <numbers>

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "core/msg/gap_description.hpp"
#include "pipelines/control/morphologies.hpp"
#include "pipelines/control/morphology_selection.hpp"
#include "test_vehicle.hpp"

namespace swiftlet::control {
namespace {

msg::VehicleDescription vehicle() {
  msg::VehicleDescription v = test::foldable_vehicle();
  v.l_pivot_m = 0.054;  // config/vehicles/foldable_580g.yaml
  v.b_arm_m = 0.0951;
  return v;
}

GapOpening opening(double roll_deg, double pitch_deg, double width, double height) {
  msg::GapDescription g;
  g.roll_deg = roll_deg;
  g.pitch_deg = pitch_deg;
  g.width_m = width;
  g.height_m = height;
  return {width, height, g.R_WG()};
}

const Eigen::Matrix3d kLevel = Eigen::Matrix3d::Identity();  // heading +x, through a window facing it

TEST(MorphologySelection, AWideGapKeepsTheCurrentMorphology) {
  const auto v = vehicle();
  const MorphologyChoice c = select_morphology(v, v.theta_rad, opening(90, 0, 0.8, 0.6), kLevel, {});
  ASSERT_TRUE(c.found);
  EXPECT_EQ(c.name, "current");
  EXPECT_EQ(c.theta_rad, v.theta_rad);
}

TEST(MorphologySelection, ANarrowWindowTakesHAndACeilingHoleO) {
  const auto v = vehicle();
  const MorphologyChoice window = select_morphology(v, v.theta_rad, opening(90, 0, 0.8, 0.30), kLevel, {});
  ASSERT_TRUE(window.found);
  EXPECT_EQ(window.name, "H");
  EXPECT_GE(window.clearance_m, 0.02);
  // X does not fit that window: the choice is needed.
  EXPECT_LT(gap_clearance_m(v, v.theta_rad, opening(90, 0, 0.8, 0.30), kLevel), 0.0);
  const MorphologyChoice hole = select_morphology(v, v.theta_rad, opening(0, 90, 0.30, 0.30), kLevel, {});
  ASSERT_TRUE(hole.found);
  EXPECT_EQ(hole.name, "O");
}

TEST(MorphologySelection, TheSmallestChangeWinsAndNothingFitsIsReported) {
  const auto v = vehicle();
  // Already in H, the narrow window needs no change.
  const std::array<double, 4> h = thesis_morphologies()[2].theta_rad;
  EXPECT_EQ(select_morphology(v, h, opening(90, 0, 0.8, 0.30), kLevel, {}).name, "current");
  // 10 cm: nothing fits; the closest is reported, not found.
  const MorphologyChoice none = select_morphology(v, v.theta_rad, opening(90, 0, 0.8, 0.10), kLevel, {});
  EXPECT_FALSE(none.found);
  EXPECT_LT(none.clearance_m, 0.0);
  // A larger margin than any morphology leaves rejects even the window H passes.
  EXPECT_FALSE(select_morphology(v, v.theta_rad, opening(90, 0, 0.8, 0.30), kLevel, {.margin_m = 0.05}).found);
}

}  // namespace
}  // namespace swiftlet::control
