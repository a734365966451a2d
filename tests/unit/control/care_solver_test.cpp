// SPDX-License-Identifier: Apache-2.0
#include "pipelines/control/care_solver.hpp"

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include "pipelines/control/morphology_model.hpp"
#include "pipelines/control/rate_lqr.hpp"
#include "test_vehicle.hpp"

namespace swiftlet::control {
namespace {

struct Problem {
  Matrix6d A;
  Matrix63d B;
  Matrix6d Q;
  Eigen::Matrix3d R;
};

Problem make_problem(const Eigen::Matrix3d& J, const RateLqrParams& p = {}) {
  Problem pr;
  RateLqr::linear_model(J, 0.03, pr.A, pr.B);
  pr.Q.setZero();
  pr.Q.diagonal() << p.q_omega, p.q_tau;
  pr.R = p.r_tau.asDiagonal();
  return pr;
}

// Independent residual (no shared code with the solver).
double residual(const Problem& pr, const Matrix6d& P) {
  const Matrix6d res = pr.A.transpose() * P + P * pr.A -
                       P * pr.B * pr.R.inverse() * pr.B.transpose() * P + pr.Q;
  return res.norm() / pr.Q.norm();
}

void expect_stabilizing_solution(const Problem& pr, const Matrix6d& P) {
  EXPECT_LT(residual(pr, P), 1e-9);
  EXPECT_LT((P - P.transpose()).norm(), 1e-12 * P.norm());
  const Eigen::SelfAdjointEigenSolver<Matrix6d> eig(P);
  EXPECT_GT(eig.eigenvalues().minCoeff(), 0.0);
  const Eigen::Matrix<double, 3, 6> K = -pr.R.inverse() * pr.B.transpose() * P;
  const Eigen::EigenSolver<Matrix6d> cl(pr.A + pr.B * K);
  EXPECT_LT(cl.eigenvalues().real().maxCoeff(), 0.0);
}

std::vector<std::array<double, 4>> morphologies() {
  std::vector<std::array<double, 4>> out{test::kThetaX, test::kThetaH, test::kThetaO,
                                         test::kThetaT};
  std::mt19937 rng(42);
  for (int i = 0; i < 8; ++i) out.push_back(test::random_theta(rng));
  return out;
}

TEST(CareSolver, ColdSolveIsTheStabilizingSolutionForAllMorphologies) {
  const msg::VehicleDescription v = test::foldable_vehicle();
  for (const auto& theta : morphologies()) {
    const Problem pr = make_problem(compute_morphology(v, theta).J_B);
    Matrix6d P = Matrix6d::Zero();
    const CareResult r = solve_care_cold(pr.A, pr.B, pr.Q, pr.R, P);
    ASSERT_TRUE(r.success()) << to_string(r.status);
    EXPECT_GT(r.sign_iterations, 0);
    EXPECT_LT(r.relative_residual, 1e-9);
    expect_stabilizing_solution(pr, P);
  }
}

TEST(CareSolver, ColdSolveCopesWithWidelyScaledWeights) {
  const msg::VehicleDescription v = test::foldable_vehicle();
  const Eigen::Matrix3d J = compute_morphology(v, test::kThetaH).J_B;
  for (const double q_scale : {1e-4, 1e-2, 1.0, 1e2, 1e4}) {
    RateLqrParams p;
    p.q_omega *= q_scale;
    p.q_tau = Eigen::Vector3d(0.1, 2.0, 30.0);
    p.r_tau = Eigen::Vector3d(0.5, 1.0, 3.0);
    const Problem pr = make_problem(J, p);
    Matrix6d P;
    const CareResult r = solve_care_cold(pr.A, pr.B, pr.Q, pr.R, P);
    ASSERT_TRUE(r.success()) << q_scale << " " << to_string(r.status);
    expect_stabilizing_solution(pr, P);
  }
}

TEST(CareSolver, WarmStartConvergesToTheColdSolution) {
  const msg::VehicleDescription v = test::foldable_vehicle();
  std::mt19937 rng(5);
  const auto thetas = morphologies();
  for (size_t i = 0; i < thetas.size(); ++i) {
    const Eigen::Matrix3d J0 = compute_morphology(v, thetas[i]).J_B;
    const Problem pr0 = make_problem(J0);
    Matrix6d P0;
    ASSERT_TRUE(solve_care_cold(pr0.A, pr0.B, pr0.Q, pr0.R, P0).success());
    // Neighbours: 5 % inertia change, and the next morphology in the list (a large step).
    for (const Eigen::Matrix3d& J1 : {Eigen::Matrix3d(1.05 * J0),
                                      compute_morphology(v, thetas[(i + 1) % thetas.size()]).J_B}) {
      const Problem pr1 = make_problem(J1);
      Matrix6d P_cold;
      ASSERT_TRUE(solve_care_cold(pr1.A, pr1.B, pr1.Q, pr1.R, P_cold).success());
      Matrix6d P_warm = P0;
      const CareResult r = solve_care_warm(pr1.A, pr1.B, pr1.Q, pr1.R, P_warm);
      ASSERT_TRUE(r.success()) << to_string(r.status);
      EXPECT_EQ(r.sign_iterations, 0);
      EXPECT_LE(r.newton_iterations, 8);
      EXPECT_LT((P_warm - P_cold).norm(), 1e-9 * P_cold.norm());
      expect_stabilizing_solution(pr1, P_warm);
    }
  }
}

TEST(CareSolver, ReportsUnstabilizableSystem) {
  const Problem pr = make_problem(test::foldable_vehicle().total_mass_kg() * 0.003 *
                                  Eigen::Matrix3d::Identity());
  Matrix6d P = Matrix6d::Constant(7.0);
  const Matrix63d B_zero = Matrix63d::Zero();  // the integrators of omega cannot be reached
  const CareResult r = solve_care_cold(pr.A, B_zero, pr.Q, pr.R, P);
  EXPECT_FALSE(r.success());
  EXPECT_NE(r.status, CareStatus::kOk);
  EXPECT_EQ(P, Matrix6d::Constant(7.0));  // untouched on failure

  // Only the roll axis actuated: yaw and pitch rates stay uncontrollable.
  Matrix63d B_partial = pr.B;
  B_partial.col(1).setZero();
  B_partial.col(2).setZero();
  Eigen::Matrix3d R = pr.R;
  EXPECT_FALSE(solve_care_cold(pr.A, B_partial, pr.Q, R, P).success());
}

TEST(CareSolver, ReportsInvalidInput) {
  const Problem pr = make_problem(0.002 * Eigen::Matrix3d::Identity());
  Matrix6d P;
  Matrix6d A_nan = pr.A;
  A_nan(0, 4) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(solve_care_cold(A_nan, pr.B, pr.Q, pr.R, P).status, CareStatus::kInvalidInput);
  EXPECT_EQ(solve_care_warm(A_nan, pr.B, pr.Q, pr.R, P).status, CareStatus::kInvalidInput);
  const Eigen::Matrix3d R_bad = -Eigen::Matrix3d::Identity();
  EXPECT_EQ(solve_care_cold(pr.A, pr.B, pr.Q, R_bad, P).status, CareStatus::kInvalidInput);
}

TEST(CareSolver, WarmStartFromANonStabilizingGuessFails) {
  const Problem pr = make_problem(0.002 * Eigen::Matrix3d::Identity());
  // P = 0 gives K = 0; A has three eigenvalues at 0, so the Lyapunov operator is singular.
  Matrix6d P = Matrix6d::Zero();
  const CareResult r = solve_care_warm(pr.A, pr.B, pr.Q, pr.R, P);
  EXPECT_FALSE(r.success());
  EXPECT_EQ(P, Matrix6d::Zero());
  // A destabilizing guess (negative definite P means positive feedback).
  P = -Matrix6d::Identity();
  EXPECT_FALSE(solve_care_warm(pr.A, pr.B, pr.Q, pr.R, P).success());
}

}  // namespace
}  // namespace swiftlet::control
