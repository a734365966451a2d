// SPDX-License-Identifier: Apache-2.0
// The rate loop's work while the arms fold (E.3.2) allocates nothing: every transition step
// recomputes the morphology (overlap losses included), re-solves the Riccati equation warm and
// inverts the allocation, and every tick runs LQR and allocation, counted by this binary's
// operator new. (A plain test: see avoidance_no_alloc_test.cpp on TEST_P beside this header.)
#include <gtest/gtest.h>

#include "../../support/count_allocations.hpp"
#include "core/msg/gravity.hpp"
#include "pipelines/control/morph_transition.hpp"
#include "pipelines/control/morphologies.hpp"
#include "pipelines/control/rate_controller.hpp"
#include "test_vehicle.hpp"

namespace swiftlet::control {
namespace {

TEST(RateLoopNoAlloc, FoldingXToOAndBackAllocatesNothing) {
  msg::VehicleDescription v = test::foldable_vehicle();
  v.overlap_loss_rotor = 0.73;
  v.overlap_loss_body = 1.0;
  RateController rc;
  ASSERT_TRUE(rc.init(v, {}));
  MorphTransition tr;
  tr.reset(v.theta_rad);
  msg::RateThrustCommand cmd;
  cmd.armed = true;
  cmd.c_mps2 = kGravity_mps2;
  const Eigen::Vector3d omega_B(0.1, -0.05, 0.02);
  int steps = 0;
  double sink = 0.0;
  const long before = ::swiftlet::testing::allocations();
  for (const NamedMorphology& target : {thesis_morphologies()[3], thesis_morphologies()[0]}) {  // O, then X
    tr.set_target(target.theta_rad);
    for (int k = 0; k < 3000; ++k) {  // 15/8 x 3 pi/4 at 2 rad/s: 2.2 s each way
      if (tr.advance(1e-3)) steps += rc.set_arm_angles(tr.step()) ? 1 : 0;
      sink += rc.step(cmd, omega_B, 1e-3).f_des_N[0];
    }
  }
  const long after = ::swiftlet::testing::allocations();
  EXPECT_EQ(after - before, 0);
  EXPECT_GT(steps, 80);  // 2 x 2.36 rad in 0.05 rad steps: the re-solves did happen
  EXPECT_GT(sink, 0.0);
  EXPECT_EQ(rc.arm_angles(), thesis_morphologies()[0].theta_rad);
}

}  // namespace
}  // namespace swiftlet::control
