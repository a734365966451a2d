// SPDX-License-Identifier: Apache-2.0
// Sec. E.4.2's trade-offs from the morphology model, against what the thesis says of Fig. E.5:
// X is symmetric; H gains angular acceleration about one body axis and loses it about the other;
// O is the smallest along both axes and gains no real agility (within 10 %); T costs hover power
// by its uneven rotors (1 and 2 nearer the CoG along x_B), and so also headroom for torque about
// both axes (the thesis says T gains about one; its uneven hover thrust leaves no room for that in
// the model); the closed-form torque bound is where a rotor saturates. (H's and O's endurance
// losses are propeller overlap, not modelled.)
#include "pipelines/control/morphology_tradeoffs.hpp"

#include <gtest/gtest.h>

#include <Eigen/LU>

#include "core/msg/gravity.hpp"
#include "pipelines/control/morphology_model.hpp"
#include "test_vehicle.hpp"

namespace swiftlet::control {
namespace {

MorphologyTradeoff of(const char* name) {
  for (const NamedMorphology& m : thesis_morphologies()) {
    if (std::string_view(m.name) == name) return morphology_tradeoff(test::foldable_vehicle(), m.theta_rad);
  }
  ADD_FAILURE() << name;
  return {};
}

TEST(MorphologyTradeoffs, XIsSymmetricAndHoversOnEqualRotors) {
  const MorphologyTradeoff x = of("X");
  ASSERT_TRUE(x.hover_feasible);
  EXPECT_NEAR(x.size_x_m, x.size_y_m, 1e-9);
  EXPECT_NEAR(x.alpha_max_x_radps2, x.alpha_max_y_radps2, 1e-6 * x.alpha_max_x_radps2);
  EXPECT_GT(x.alpha_max_x_radps2, 10.0);
  const double f = x.hover_thrust_N[0];
  for (double fi : x.hover_thrust_N) EXPECT_NEAR(fi, f, 1e-9);
  EXPECT_NEAR(4.0 * f, test::foldable_vehicle().total_mass_kg() * kGravity_mps2, 1e-9);
  const NormalizedTradeoff n = normalized_to(x, x);
  for (double v : {n.alpha_x, n.alpha_y, n.size_x, n.size_y, n.endurance}) EXPECT_DOUBLE_EQ(v, 1.0);
}

TEST(MorphologyTradeoffs, HTradesOneAxisForTheOtherOIsSmallestAndTCostsPower) {
  const MorphologyTradeoff x = of("X");
  const NormalizedTradeoff h = normalized_to(of("H"), x);
  EXPECT_GT(std::max(h.alpha_x, h.alpha_y), 1.0);
  EXPECT_LT(std::min(h.alpha_x, h.alpha_y), 1.0);
  EXPECT_GT(h.size_y, 1.5);  // narrow across: the vertical gap
  EXPECT_LT(h.size_x, 1.0);
  const NormalizedTradeoff o = normalized_to(of("O"), x);
  EXPECT_GT(o.size_x, 1.0);
  EXPECT_GT(o.size_y, 1.0);
  EXPECT_NEAR(o.alpha_x, 1.0, 0.1);
  EXPECT_NEAR(o.alpha_y, 1.0, 0.1);
  // T hovers on uneven rotors: 1 and 2, nearer the CoG along x_B, work harder; it costs power.
  const MorphologyTradeoff t = of("T");
  EXPECT_GT(t.hover_thrust_N[0], 1.05 * t.hover_thrust_N[2]);
  EXPECT_GT(t.hover_thrust_N[1], 1.05 * t.hover_thrust_N[3]);
  const NormalizedTradeoff tn = normalized_to(t, x);
  EXPECT_LT(tn.endurance, 1.0);
  EXPECT_LT(std::max(tn.alpha_x, tn.alpha_y), 1.0);
  // The front is clear of propellers: rotors 1 and 2 no further forward than the pivots.
  const MorphologyModel mt = compute_morphology(test::foldable_vehicle(), t.theta_rad);
  EXPECT_LT(mt.r_rotor_B[0].x(), test::foldable_vehicle().l_pivot_m + 1e-9);
  EXPECT_LT(mt.r_rotor_B[1].x(), test::foldable_vehicle().l_pivot_m + 1e-9);
}

// The roll bound is where one rotor reaches a limit while the others keep the hover thrust and no
// other torque: a little more saturates it, as the allocation says.
TEST(MorphologyTradeoffs, TheTorqueBoundIsWhereTheFirstRotorSaturates) {
  const msg::VehicleDescription v = test::foldable_vehicle();
  for (const NamedMorphology& nm : thesis_morphologies()) {
    const MorphologyTradeoff t = morphology_tradeoff(v, nm.theta_rad);
    const MorphologyModel m = compute_morphology(v, nm.theta_rad);
    const double tau = t.alpha_max_x_radps2 * m.J_B(0, 0);
    const Eigen::Matrix4d A_inv = m.allocation.inverse();
    for (double sense : {1.0, -1.0}) {
      const Eigen::Vector4d at = A_inv * Eigen::Vector4d(m.mass_kg * kGravity_mps2, sense * tau, 0, 0);
      EXPECT_GE(at.minCoeff(), v.f_min_N - 1e-9) << nm.name;
      EXPECT_LE(at.maxCoeff(), v.f_max_N + 1e-9) << nm.name;
    }
    const auto beyond = [&](double sense) {
      const Eigen::Vector4d f = A_inv * Eigen::Vector4d(m.mass_kg * kGravity_mps2, sense * 1.01 * tau, 0, 0);
      return f.minCoeff() < v.f_min_N || f.maxCoeff() > v.f_max_N;
    };
    EXPECT_TRUE(beyond(1.0) || beyond(-1.0)) << nm.name;
  }
}

}  // namespace
}  // namespace swiftlet::control
