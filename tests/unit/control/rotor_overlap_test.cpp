// SPDX-License-Identifier: Apache-2.0
// The overlap model of E.4.2 (rotor_overlap.hpp): the geometry against closed forms and a Monte
// Carlo estimate, the calibration (5 % at a 30 %-of-radius overlap), and on the foldable vehicle
// which rotors lose thrust in each morphology — none in X, the lower ones in H and T, all in O,
// O the most — and that the allocation carries it.
#include <numbers>
#include <random>

#include <gtest/gtest.h>

#include "pipelines/control/morphologies.hpp"
#include "pipelines/control/morphology_model.hpp"
#include "pipelines/control/rotor_overlap.hpp"
#include "test_vehicle.hpp"

namespace swiftlet::control {
namespace {

msg::VehicleDescription vehicle_with_losses() {
  msg::VehicleDescription v = test::foldable_vehicle();
  v.l_pivot_m = 0.054;  // as config/vehicles/foldable_580g.yaml: H's propellers overlap 30 % of r
  v.b_arm_m = 0.0951;
  v.rotor_z_offset_m = 0.01;
  v.overlap_loss_rotor = 0.73;
  v.overlap_loss_body = 1.0;
  return v;
}

std::array<double, 4> named(const char* name) {
  for (const NamedMorphology& m : thesis_morphologies()) {
    if (std::string(m.name) == name) return m.theta_rad;
  }
  ADD_FAILURE() << name;
  return {};
}

TEST(RotorOverlap, LensAreaMatchesClosedFormsAndLimits) {
  EXPECT_DOUBLE_EQ(disk_overlap_fraction(0.0, 0.1), 1.0);
  EXPECT_DOUBLE_EQ(disk_overlap_fraction(0.2, 0.1), 0.0);
  EXPECT_DOUBLE_EQ(disk_overlap_fraction(0.5, 0.1), 0.0);
  // d = r: the lens is 2/3·π − √3/2 of r², over π r².
  EXPECT_NEAR(disk_overlap_fraction(0.1, 0.1), (2.0 * std::numbers::pi / 3.0 - std::sqrt(3.0) / 2.0) / std::numbers::pi,
              1e-12);
}

TEST(RotorOverlap, DiskOverSquareMatchesMonteCarlo) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double r = 0.06, h = 0.045;
  for (const Eigen::Vector2d& c : {Eigen::Vector2d(0.0, 0.0), Eigen::Vector2d(0.08, 0.02), Eigen::Vector2d(-0.041, 0.054),
                                  Eigen::Vector2d(0.2, 0.0)}) {
    int in = 0, total = 0;
    while (total < 200000) {
      const Eigen::Vector2d p(u(rng) * r, u(rng) * r);
      if (p.squaredNorm() > r * r) continue;
      ++total;
      const Eigen::Vector2d q = c + p;
      in += std::abs(q.x()) <= h && std::abs(q.y()) <= h;
    }
    EXPECT_NEAR(disk_over_square_fraction(c, r, h), static_cast<double>(in) / total, 3e-3) << c.transpose();
  }
}

TEST(RotorOverlap, ThirtyPercentOfTheRadiusCostsTheLowerPropellerFivePercent) {
  const double r = 0.0635;
  const double lens = disk_overlap_fraction(1.7 * r, r);  // overlap depth 0.3 r
  EXPECT_NEAR(0.73 * lens, 0.05, 0.002);
}

TEST(RotorOverlap, LossesPerMorphologyOnTheFoldableVehicle) {
  const msg::VehicleDescription v = vehicle_with_losses();
  const auto eta = [&](const char* name) { return compute_morphology(v, named(name)).thrust_efficiency; };
  for (double e : eta("X")) EXPECT_DOUBLE_EQ(e, 1.0);
  // H: rotors 1 (upper) and 2 (lower) side by side in front, 3 (upper) and 4 (lower) behind.
  const auto h = eta("H");
  EXPECT_DOUBLE_EQ(h[0], 1.0);
  EXPECT_DOUBLE_EQ(h[2], 1.0);
  EXPECT_NEAR(h[1], 0.95, 0.003);
  EXPECT_NEAR(h[3], 0.95, 0.003);
  // T: only the rear pair overlaps (rotor 4 is the lower one there).
  const auto t = eta("T");
  EXPECT_DOUBLE_EQ(t[0], 1.0);
  EXPECT_DOUBLE_EQ(t[1], 1.0);
  EXPECT_DOUBLE_EQ(t[2], 1.0);
  EXPECT_NEAR(t[3], 0.95, 0.003);
  // O: every propeller over the body, the lower ones under two others as well: the most loss.
  const auto o = eta("O");
  double o_total = 0.0, h_total = 0.0;
  for (size_t i = 0; i < 4; ++i) {
    EXPECT_LT(o[i], 0.9) << i;
    o_total += o[i];
    h_total += h[i];
  }
  EXPECT_LT(o[1], o[0]);
  EXPECT_LT(o_total, h_total);
  // Without coefficients (a rigid vehicle's file) nothing is lost anywhere.
  msg::VehicleDescription rigid = v;
  rigid.overlap_loss_rotor = rigid.overlap_loss_body = 0.0;
  for (double e : compute_morphology(rigid, named("O")).thrust_efficiency) EXPECT_DOUBLE_EQ(e, 1.0);
}

TEST(RotorOverlap, TheAllocationCarriesTheLossAndIgnoreDropsIt) {
  const msg::VehicleDescription v = vehicle_with_losses();
  const MorphologyModel modelled = compute_morphology(v, named("O"));
  const MorphologyModel ignored = compute_morphology(v, named("O"), Overlap::Ignore);
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(modelled.allocation(0, i), modelled.thrust_efficiency[static_cast<size_t>(i)], 1e-12);
    EXPECT_DOUBLE_EQ(ignored.allocation(0, i), 1.0);
    // The lever-arm torques scale with the thrust kept; the drag torque (row 3) with the effort.
    EXPECT_NEAR(modelled.allocation(1, i), modelled.thrust_efficiency[static_cast<size_t>(i)] * ignored.allocation(1, i), 1e-12);
    EXPECT_NEAR(modelled.allocation(3, i), ignored.allocation(3, i), 1e-12);
  }
  EXPECT_EQ(modelled.J_B, ignored.J_B);
}

}  // namespace
}  // namespace swiftlet::control
