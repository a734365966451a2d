// SPDX-License-Identifier: Apache-2.0
// SQP real-time iterations of the PAMPC against its own model: from a hover, a pose jump at equal
// height (the hover-to-hover experiment of B.5.2) converges, with inputs inside their boxes.
#include "pipelines/control/pampc/pampc_rti.hpp"

#include <gtest/gtest.h>

namespace swiftlet::control::pampc {
namespace {

StateVec hover_at(const Eigen::Vector3d& p) {
  StateVec x = StateVec::Zero();
  x.segment<3>(0) = p;
  x(3) = 1.0;  // q = identity (w first)
  return x;
}

TEST(PampcRti, HoverToHoverConvergesOnTheModel) {
  PampcRtiParams params;
  params.model.p_f_W = Eigen::Vector3d(3.0, 0.0, 0.0);
  PampcRti mpc;
  ASSERT_TRUE(mpc.init(params));
  StateVec x = hover_at({0.0, 0.0, 1.0});
  mpc.reset(x);
  StageReference target;
  target.x_ref = hover_at({1.0, 1.0, 1.0});
  target.u_ref(0) = 9.81;
  for (int k = 0; k <= kHorizon; ++k) mpc.set_reference(k, target);
  // Closed loop on the model at 100 Hz: one RTI per tick, the plant integrates 10 ms per tick.
  PampcModelParams fine = params.model;
  fine.dt_s = 0.01;
  const PampcModel plant(fine);
  int solved = 0;
  for (int tick = 0; tick < 600; ++tick) {
    mpc.prepare();
    const PampcRti::Result r = mpc.feedback(x);
    ASSERT_TRUE(r.ok) << "tick " << tick;
    ++solved;
    EXPECT_GE(r.u0(0), params.model.c_min_mps2 - 1e-6);
    EXPECT_LE(r.u0(0), params.model.c_max_mps2 + 1e-6);
    for (int i = 0; i < 3; ++i) EXPECT_LE(std::abs(r.u0(1 + i)), params.model.omega_max_radps(i) + 1e-6);
    x = plant.rk4(x, r.u0);
    x.segment<4>(3).normalize();
  }
  EXPECT_EQ(solved, 600);
  EXPECT_LT((x.segment<3>(0) - Eigen::Vector3d(1.0, 1.0, 1.0)).norm(), 0.05);
  EXPECT_LT(x.segment<3>(7).norm(), 0.05);
}

TEST(PampcRti, RejectsAHorizonItWasNotBuiltFor) {
  PampcRtiParams params;
  params.model.horizon_n = 10;
  PampcRti mpc;
  EXPECT_FALSE(mpc.init(params));
}

}  // namespace
}  // namespace swiftlet::control::pampc
