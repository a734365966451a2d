// SPDX-License-Identifier: Apache-2.0
// The shared mission bookkeeping: the idle gate restarts its wait on an invalid estimate; the mode
// clock reports changes only in the step they happen and the time in the current mode.
#include "pipelines/mission/mode_clock.hpp"

#include <gtest/gtest.h>

namespace swiftlet::mission {
namespace {

TEST(IdleGate, WaitsForAnUnbrokenValidStretch) {
  IdleGate gate;
  msg::StateEstimate x;
  x.valid = true;
  EXPECT_FALSE(gate.passed(x, 0, 1.0));
  EXPECT_FALSE(gate.passed(x, 900'000'000, 1.0));
  x.valid = false;
  EXPECT_FALSE(gate.passed(x, 950'000'000, 1.0));  // restarts the wait
  x.valid = true;
  EXPECT_FALSE(gate.passed(x, 1'000'000'000, 1.0));
  EXPECT_FALSE(gate.passed(x, 1'900'000'000, 1.0));
  EXPECT_TRUE(gate.passed(x, 2'000'000'000, 1.0));
}

TEST(ModeClock, ReportsChangesForOneStepAndTimeInMode) {
  ModeClock clock;
  clock.begin_step();
  EXPECT_EQ(clock.mode(), msg::MissionMode::Idle);
  EXPECT_FALSE(clock.changed());
  clock.enter(msg::MissionMode::Takeoff, 2'000'000'000);
  EXPECT_TRUE(clock.changed());
  clock.begin_step();
  EXPECT_FALSE(clock.changed());
  EXPECT_EQ(clock.mode(), msg::MissionMode::Takeoff);
  EXPECT_DOUBLE_EQ(clock.in_mode_s(3'500'000'000), 1.5);
}

}  // namespace
}  // namespace swiftlet::mission
