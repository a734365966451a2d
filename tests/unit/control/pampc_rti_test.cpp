// SPDX-License-Identifier: Apache-2.0
// SQP real-time iterations of the PAMPC against its own model: from a hover, a pose jump at equal
// height (the hover-to-hover experiment of B.5.2) converges, with inputs inside their boxes.
#include "pipelines/control/pampc/pampc_rti.hpp"

#include <gtest/gtest.h>

#include "core/msg/gravity.hpp"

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
  target.u_ref(0) = kGravity_mps2;
  for (int k = 0; k <= kHorizon; ++k) mpc.set_reference(k, target);
  // Closed loop on the model at 100 Hz: one RTI per tick, the plant integrates 10 ms per tick.
  PampcModelParams fine = params.model;
  fine.dt_s = 0.01;
  const PampcModel plant(fine);
  int solved = 0;
  ASSERT_TRUE(mpc.prepare(x));
  for (int tick = 0; tick < 600; ++tick) {
    const PampcRti::Result r = mpc.feedback(x);
    ASSERT_TRUE(r.ok) << "tick " << tick;
    ++solved;
    EXPECT_GE(r.u0(0), params.model.c_min_mps2 - 1e-6);
    EXPECT_LE(r.u0(0), params.model.c_max_mps2 + 1e-6);
    for (int i = 0; i < 3; ++i) EXPECT_LE(std::abs(r.u0(1 + i)), params.model.omega_max_radps(i) + 1e-6);
    ASSERT_TRUE(mpc.prepare(mpc.predict(x, r.u0, 0.01))) << "tick " << tick;
    x = plant.rk4(x, r.u0);
    x.segment<4>(3).normalize();
  }
  EXPECT_EQ(solved, 600);
  EXPECT_LT((x.segment<3>(0) - Eigen::Vector3d(1.0, 1.0, 1.0)).norm(), 0.05);
  EXPECT_LT(x.segment<3>(7).norm(), 0.05);
}

// The feedback phase's tangential predictor is the QP solved at the new initial state: prepared at
// x0 and corrected to x0 + d, u0 matches the same QP solved from x0 + d while the active set is
// unchanged; without the correction the error is first order in |d|.
TEST(PampcRti, FeedbackPredictorMatchesTheQpSolvedAtTheNewState) {
  PampcRtiParams params;
  params.model.p_f_W = Eigen::Vector3d(3.0, 0.5, 0.0);
  StageReference target;
  target.x_ref = hover_at({1.0, 1.0, 1.0});
  target.u_ref(0) = kGravity_mps2;
  const StateVec x0 = hover_at({0.0, 0.0, 1.0});
  StateVec dir = StateVec::Zero();
  dir.segment<3>(0) << 0.3, -0.2, 0.1;
  dir.segment<3>(7) << 0.5, 0.4, -0.3;
  auto make = [&](PampcRti& mpc) {
    ASSERT_TRUE(mpc.init(params));
    mpc.reset(x0);
    for (int k = 0; k <= kHorizon; ++k) mpc.set_reference(k, target);
  };
  for (const double scale : {0.1, 0.05, 0.025}) {
    PampcRti predicted, exact;
    make(predicted);
    make(exact);
    const StateVec x1 = x0 + scale * dir;
    ASSERT_TRUE(predicted.prepare(x0));
    ASSERT_TRUE(exact.prepare(x1));
    const PampcRti::Result rp = predicted.feedback(x1);
    const PampcRti::Result re = exact.feedback(x1);
    ASSERT_TRUE(rp.ok && re.ok);
    PampcRti uncorrected;
    make(uncorrected);
    ASSERT_TRUE(uncorrected.prepare(x0));
    const PampcRti::Result ru = uncorrected.feedback(x0);
    const double err = (rp.u0 - re.u0).norm();
    const double err_uncorrected = (ru.u0 - re.u0).norm();
    // Same linearization, same active set: the predictor is the QP solution (5e-9 measured).
    EXPECT_LT(err, 1e-5 * err_uncorrected) << "scale " << scale;
  }
}

TEST(PampcRti, FeedbackWithoutAPreparedSolutionFails) {
  PampcRti mpc;
  ASSERT_TRUE(mpc.init(PampcRtiParams{}));
  const StateVec x = hover_at({0.0, 0.0, 1.0});
  mpc.reset(x);
  EXPECT_FALSE(mpc.feedback(x).ok);
  ASSERT_TRUE(mpc.prepare(x));
  EXPECT_TRUE(mpc.feedback(x).ok);
  EXPECT_FALSE(mpc.feedback(x).ok);  // one feedback per preparation
}

TEST(PampcRti, RejectsAHorizonItWasNotBuiltFor) {
  PampcRtiParams params;
  params.model.horizon_n = 10;
  PampcRti mpc;
  EXPECT_FALSE(mpc.init(params));
}

}  // namespace
}  // namespace swiftlet::control::pampc
