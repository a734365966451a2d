// SPDX-License-Identifier: Apache-2.0
// In-flight transitions cut into small steps (E.3.2, morph_transition.hpp): the arms arrive
// together on a quintic profile peaking at the set rate, no step moves an arm by more than
// step_rad (plus one tick), a new target mid-way starts from where the servos were sent, and at rest nothing
// is due.
#include <cmath>

#include <gtest/gtest.h>

#include "pipelines/control/morph_transition.hpp"

namespace swiftlet::control {
namespace {

constexpr std::array<double, 4> kX{0.7853981633974483, 0.7853981633974483, 0.7853981633974483, 0.7853981633974483};
constexpr std::array<double, 4> kT{1.5707963267948966, 0.0, 0.0, 1.5707963267948966};

TEST(MorphTransition, WalksToTheTargetInSmallSynchronizedSteps) {
  MorphTransition tr({.rate_radps = 2.0, .step_rad = 0.05});
  tr.reset(kX);
  EXPECT_FALSE(tr.advance(1e-3));
  tr.set_target(kT);
  ASSERT_TRUE(tr.moving());
  std::array<double, 4> last = kX, prev_ramp = kX;
  int steps = 0, ticks = 0;
  double peak = 0.0;
  while (tr.moving() && ticks < 10000) {
    ++ticks;
    const bool due = tr.advance(1e-3);
    peak = std::max(peak, std::abs(tr.ramp()[0] - prev_ramp[0]) / 1e-3);
    prev_ramp = tr.ramp();
    if (!due) continue;
    ++steps;
    double largest = 0.0;
    for (size_t i = 0; i < 4; ++i) largest = std::max(largest, std::abs(tr.step()[i] - last[i]));
    EXPECT_LE(largest, 0.05 + 2.0 * 1.875 * 1e-3 + 1e-12);
    // On the straight line from X to T: every arm has gone the same share of its way.
    const double share = (tr.step()[0] - kX[0]) / (kT[0] - kX[0]);
    for (size_t i = 1; i < 4; ++i) EXPECT_NEAR((tr.step()[i] - kX[i]) / (kT[i] - kX[i]), share, 1e-12);
    last = tr.step();
  }
  EXPECT_EQ(tr.step(), kT);
  // pi/4 peaking at 2 rad/s: 15/8 x 393 ms = 736 ms, in 16 steps of 0.05 rad (the last shorter).
  EXPECT_NEAR(ticks, 736, 1);
  EXPECT_EQ(steps, 16);
  EXPECT_NEAR(peak, 2.0, 0.01);
  EXPECT_FALSE(tr.advance(1e-3));
}

TEST(MorphTransition, ANewTargetStartsFromTheLastStep) {
  MorphTransition tr({.rate_radps = 2.0, .step_rad = 0.05});
  tr.reset(kX);
  tr.set_target(kT);
  for (int k = 0; k < 300; ++k) tr.advance(1e-3);
  const std::array<double, 4> mid = tr.ramp();
  tr.set_target(kX);
  EXPECT_TRUE(tr.moving());
  int ticks = 0;
  std::array<double, 4> prev = mid;
  while (tr.moving()) {
    tr.advance(1e-3);
    for (size_t i = 0; i < 4; ++i) EXPECT_LT(std::abs(tr.ramp()[i] - prev[i]), 2.0 * 1e-3 + 1e-12);  // no jump
    prev = tr.ramp();
    ++ticks;
  }
  EXPECT_EQ(tr.step(), kX);
  EXPECT_NEAR(ticks, 1.875 * std::abs(mid[0] - kX[0]) / 2.0 * 1000.0, 1.5);
  // The same target again: nothing to do.
  tr.set_target(kX);
  EXPECT_FALSE(tr.moving());
}

}  // namespace
}  // namespace swiftlet::control
