// SPDX-License-Identifier: Apache-2.0
// Tests of the PAMPC Riccati interior-point QP solver against dense references built here:
// the unconstrained LQ problem against a FullPivLU solve of the full KKT matrix, boxed problems
// against a plain dense primal-dual interior point (fixed centering, no Riccati), plus KKT
// residuals recomputed from the returned solution, error reporting and warm starting.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <random>
#include <vector>

#include <Eigen/Dense>

#include "pipelines/control/pampc/riccati_ipm.hpp"

namespace {

using swiftlet::control::pampc::OcpQp;
using swiftlet::control::pampc::OcpQpSolution;
using swiftlet::control::pampc::QpInfo;
using swiftlet::control::pampc::QpStatus;
using swiftlet::control::pampc::RiccatiIpm;
using Eigen::MatrixXd;
using Eigen::VectorXd;

constexpr double kInf = std::numeric_limits<double>::infinity();

// ---------------------------------------------------------------- random problems
template <int NX, int NU, int N>
OcpQp<NX, NU, N> random_qp(unsigned seed, bool boxes, int n_bounded_states) {
  using Qp = OcpQp<NX, NU, N>;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  auto rnd = [&](auto& m) {
    for (int i = 0; i < m.rows(); ++i)
      for (int j = 0; j < m.cols(); ++j) m(i, j) = uni(rng);
  };
  Qp qp;
  rnd(qp.x0);
  for (int k = 0; k < N; ++k) {
    typename Qp::MatXX M;
    rnd(M);
    // Spectral radius roughly in [0.6, 1.2]: stable and unstable stages.
    const double rho = 0.9 + 0.3 * uni(rng);
    qp.A[k] = rho * M / std::max(1e-9, M.eigenvalues().cwiseAbs().maxCoeff());
    rnd(qp.B[k]);
    rnd(qp.b[k]);
    qp.b[k] *= 0.1;
    Eigen::Matrix<double, NX + NU, NX + NU> W;
    rnd(W);
    Eigen::Matrix<double, NX + NU, NX + NU> H = W.transpose() * W / (NX + NU);
    H.diagonal().array() += 0.1;
    qp.Q[k] = H.template topLeftCorner<NX, NX>();
    qp.S[k] = H.template bottomLeftCorner<NU, NX>();
    qp.R[k] = H.template bottomRightCorner<NU, NU>();
    rnd(qp.q[k]);
    rnd(qp.r[k]);
    qp.q[k] *= 3.0;
    qp.r[k] *= 3.0;
  }
  typename Qp::MatXX W;
  rnd(W);
  qp.Q[N] = W.transpose() * W / NX + 0.1 * Qp::MatXX::Identity();
  rnd(qp.q[N]);
  qp.Q[0].setZero();
  qp.q[0].setZero();
  if (!boxes) return qp;
  // A feasible trajectory (inputs inside half the box) guarantees the state boxes built around
  // it are consistent; the random linear costs then push against them in some stages.
  typename Qp::VecX x = qp.x0;
  std::array<typename Qp::VecX, N + 1> xs;
  xs[0] = x;
  for (int k = 0; k < N; ++k) {
    for (int i = 0; i < NU; ++i) {
      const double half = 0.2 + 0.8 * (0.5 + 0.5 * uni(rng));
      qp.u_lo[k][i] = -half + 0.2 * uni(rng);
      qp.u_hi[k][i] = qp.u_lo[k][i] + 2.0 * half;
    }
    const typename Qp::VecU mid = 0.5 * (qp.u_lo[k] + qp.u_hi[k]);
    typename Qp::VecU u;
    for (int i = 0; i < NU; ++i) u[i] = mid[i] + 0.25 * (qp.u_hi[k][i] - qp.u_lo[k][i]) * uni(rng);
    x = qp.A[k] * x + qp.B[k] * u + qp.b[k];
    xs[k + 1] = x;
  }
  for (int k = 1; k <= N; ++k) {
    for (int i = NX - n_bounded_states; i < NX; ++i) {
      qp.x_lo[k][i] = xs[k][i] - 0.1 - 0.3 * (0.5 + 0.5 * uni(rng));
      qp.x_hi[k][i] = xs[k][i] + 0.1 + 0.3 * (0.5 + 0.5 * uni(rng));
    }
  }
  return qp;
}

// ---------------------------------------------------------------- dense formulation
// Unknowns w = [u_0, x_1, u_1, x_2, ..., u_{N-1}, x_N]; equalities G w = -c with rows
// A_k x_k + B_k u_k + b_k - x_{k+1}, so the equality multipliers equal the solver's lambda.
struct Dense {
  MatrixXd H, G;
  VectorXd g, c;
  std::vector<int> idx;     // bounded variable index
  std::vector<double> bnd;  // bound value
  std::vector<double> sgn;  // +1 lower (w - b >= 0), -1 upper (b - w >= 0)
};

template <int NX, int NU, int N>
int u_index(int k) { return k * (NX + NU); }
template <int NX, int NU, int N>
int x_index(int k) { return (k - 1) * (NX + NU) + NU; }  // k >= 1

template <int NX, int NU, int N>
Dense dense(const OcpQp<NX, NU, N>& qp) {
  const int n = N * (NX + NU), m = N * NX;
  Dense d;
  d.H = MatrixXd::Zero(n, n);
  d.g = VectorXd::Zero(n);
  d.G = MatrixXd::Zero(m, n);
  d.c = VectorXd::Zero(m);
  for (int k = 0; k < N; ++k) {
    const int iu = u_index<NX, NU, N>(k);
    d.H.block(iu, iu, NU, NU) = qp.R[k];
    d.g.segment(iu, NU) = qp.r[k];
    if (k == 0) {
      d.g.segment(iu, NU) += qp.S[0] * qp.x0;
    } else {
      const int ix = x_index<NX, NU, N>(k);
      d.H.block(iu, ix, NU, NX) = qp.S[k];
      d.H.block(ix, iu, NX, NU) = qp.S[k].transpose();
    }
    const int row = k * NX;
    d.G.block(row, iu, NX, NU) = qp.B[k];
    d.G.block(row, x_index<NX, NU, N>(k + 1), NX, NX) = -MatrixXd::Identity(NX, NX);
    d.c.segment(row, NX) = qp.b[k];
    if (k == 0) {
      d.c.segment(row, NX) += qp.A[0] * qp.x0;
    } else {
      d.G.block(row, x_index<NX, NU, N>(k), NX, NX) = qp.A[k];
    }
  }
  for (int k = 1; k <= N; ++k) {
    const int ix = x_index<NX, NU, N>(k);
    d.H.block(ix, ix, NX, NX) = qp.Q[k];
    d.g.segment(ix, NX) = qp.q[k];
  }
  auto add = [&](int base, int len, const auto& lo, const auto& hi) {
    for (int i = 0; i < len; ++i) {
      if (std::isfinite(lo[i])) {
        d.idx.push_back(base + i);
        d.bnd.push_back(lo[i]);
        d.sgn.push_back(1.0);
      }
      if (std::isfinite(hi[i])) {
        d.idx.push_back(base + i);
        d.bnd.push_back(hi[i]);
        d.sgn.push_back(-1.0);
      }
    }
  };
  for (int k = 0; k < N; ++k) add(u_index<NX, NU, N>(k), NU, qp.u_lo[k], qp.u_hi[k]);
  for (int k = 1; k <= N; ++k) add(x_index<NX, NU, N>(k), NX, qp.x_lo[k], qp.x_hi[k]);
  return d;
}

// Equality-constrained QP by one FullPivLU solve of the KKT matrix.
VectorXd dense_kkt_solve(const Dense& d, VectorXd* lambda) {
  const int n = static_cast<int>(d.g.size()), m = static_cast<int>(d.c.size());
  MatrixXd K = MatrixXd::Zero(n + m, n + m);
  K.topLeftCorner(n, n) = d.H;
  K.topRightCorner(n, m) = d.G.transpose();
  K.bottomLeftCorner(m, n) = d.G;
  VectorXd rhs(n + m);
  rhs << -d.g, -d.c;
  const VectorXd sol = K.fullPivLu().solve(rhs);
  if (lambda) *lambda = sol.tail(m);
  return sol.head(n);
}

// Plain infeasible-start primal-dual interior point with fixed centering sigma = 0.1 on the dense
// QP; slow but independent of the Riccati machinery and of Mehrotra's heuristics.
bool dense_ipm(const Dense& d, VectorXd& w, VectorXd& lambda) {
  const int n = static_cast<int>(d.g.size()), m = static_cast<int>(d.c.size());
  const int p = static_cast<int>(d.idx.size());
  w = VectorXd::Zero(n);
  lambda = VectorXd::Zero(m);
  VectorXd s = VectorXd::Ones(p), z = VectorXd::Ones(p);
  for (int it = 0; it < 300; ++it) {
    VectorXd rd = d.H * w + d.g + d.G.transpose() * lambda;
    VectorXd rs(p);
    for (int j = 0; j < p; ++j) {
      rd[d.idx[j]] -= d.sgn[j] * z[j];
      rs[j] = d.sgn[j] * (w[d.idx[j]] - d.bnd[j]) - s[j];
    }
    const VectorXd re = d.G * w + d.c;
    const double mu = p > 0 ? s.dot(z) / p : 0.0;
    const double res = std::max({rd.cwiseAbs().maxCoeff(), re.cwiseAbs().maxCoeff(),
                                 p > 0 ? rs.cwiseAbs().maxCoeff() : 0.0, mu});
    if (res < 1e-12) return true;
    const double target = 0.1 * mu;
    MatrixXd K = MatrixXd::Zero(n + m, n + m);
    K.topLeftCorner(n, n) = d.H;
    K.topRightCorner(n, m) = d.G.transpose();
    K.bottomLeftCorner(m, n) = d.G;
    VectorXd rhs(n + m);
    rhs << -rd, -re;
    for (int j = 0; j < p; ++j) {
      const int i = d.idx[j];
      K(i, i) += z[j] / s[j];
      rhs[i] -= d.sgn[j] * (s[j] * z[j] - target + z[j] * rs[j]) / s[j];
    }
    const VectorXd step = K.partialPivLu().solve(rhs);
    const VectorXd dw = step.head(n);
    VectorXd ds(p), dz(p);
    for (int j = 0; j < p; ++j) {
      ds[j] = d.sgn[j] * dw[d.idx[j]] + rs[j];
      dz[j] = (-s[j] * z[j] + target - z[j] * ds[j]) / s[j];
    }
    double a = 1.0;
    for (int j = 0; j < p; ++j) {
      if (ds[j] < 0) a = std::min(a, -0.99 * s[j] / ds[j]);
      if (dz[j] < 0) a = std::min(a, -0.99 * z[j] / dz[j]);
    }
    w += a * dw;
    lambda += a * step.tail(m);
    s += a * ds;
    z += a * dz;
  }
  return false;
}

// ---------------------------------------------------------------- independent KKT check
struct Kkt {
  double stationarity = 0, dynamics = 0, bound_violation = 0, complementarity = 0, min_dual = 0;
};

template <int NX, int NU, int N>
Kkt kkt(const OcpQp<NX, NU, N>& qp, const OcpQpSolution<NX, NU, N>& s) {
  Kkt r;
  auto upd = [](double& acc, double v) { acc = std::max(acc, v); };
  upd(r.dynamics, (s.x[0] - qp.x0).cwiseAbs().maxCoeff());
  auto box = [&](const auto& y, const auto& lo, const auto& hi, const auto& zl, const auto& zh) {
    for (int i = 0; i < y.size(); ++i) {
      upd(r.bound_violation, std::max(lo[i] - y[i], y[i] - hi[i]));
      if (std::isfinite(lo[i])) upd(r.complementarity, std::abs(zl[i] * (y[i] - lo[i])));
      if (std::isfinite(hi[i])) upd(r.complementarity, std::abs(zh[i] * (hi[i] - y[i])));
      if (!std::isfinite(lo[i])) upd(r.complementarity, std::abs(zl[i]));
      if (!std::isfinite(hi[i])) upd(r.complementarity, std::abs(zh[i]));
      r.min_dual = std::min({r.min_dual, zl[i], zh[i]});
    }
  };
  for (int k = 0; k < N; ++k) {
    const auto gu = qp.R[k] * s.u[k] + qp.S[k] * s.x[k] + qp.r[k] + qp.B[k].transpose() * s.lambda[k] -
                    s.z_u_lo[k] + s.z_u_hi[k];
    upd(r.stationarity, gu.cwiseAbs().maxCoeff());
    upd(r.dynamics, (qp.A[k] * s.x[k] + qp.B[k] * s.u[k] + qp.b[k] - s.x[k + 1]).cwiseAbs().maxCoeff());
    box(s.u[k], qp.u_lo[k], qp.u_hi[k], s.z_u_lo[k], s.z_u_hi[k]);
  }
  for (int k = 1; k <= N; ++k) {
    Eigen::Matrix<double, NX, 1> gx = qp.Q[k] * s.x[k] + qp.q[k] - s.lambda[k - 1] - s.z_x_lo[k] + s.z_x_hi[k];
    if (k < N) gx += qp.S[k].transpose() * s.u[k] + qp.A[k].transpose() * s.lambda[k];
    upd(r.stationarity, gx.cwiseAbs().maxCoeff());
    box(s.x[k], qp.x_lo[k], qp.x_hi[k], s.z_x_lo[k], s.z_x_hi[k]);
  }
  return r;
}

template <int NX, int NU, int N>
VectorXd stack(const OcpQpSolution<NX, NU, N>& s) {
  VectorXd w(N * (NX + NU));
  for (int k = 0; k < N; ++k) {
    w.segment(u_index<NX, NU, N>(k), NU) = s.u[k];
    w.segment(x_index<NX, NU, N>(k + 1), NX) = s.x[k + 1];
  }
  return w;
}

template <int NX, int NU, int N>
VectorXd stack_lambda(const OcpQpSolution<NX, NU, N>& s) {
  VectorXd l(N * NX);
  for (int k = 0; k < N; ++k) l.segment(k * NX, NX) = s.lambda[k];
  return l;
}

// ---------------------------------------------------------------- tests
TEST(RiccatiIpm, UnconstrainedEqualsDenseKktSolve) {
  for (unsigned seed = 1; seed <= 5; ++seed) {
    const auto qp = random_qp<10, 4, 20>(seed, false, 0);
    auto solver = std::make_unique<RiccatiIpm<10, 4, 20>>();
    const QpInfo info = solver->solve(qp);
    ASSERT_EQ(info.status, QpStatus::kSolved) << to_string(info.status);
    EXPECT_LE(info.iterations, 2);  // one Newton step solves an equality-constrained QP
    VectorXd lambda;
    const VectorXd w = dense_kkt_solve(dense(qp), &lambda);
    const double scale = std::max(1.0, w.cwiseAbs().maxCoeff());
    EXPECT_LT((stack(solver->solution()) - w).cwiseAbs().maxCoeff(), 1e-8 * scale) << "seed " << seed;
    EXPECT_LT((stack_lambda(solver->solution()) - lambda).cwiseAbs().maxCoeff(),
              1e-8 * std::max(1.0, lambda.cwiseAbs().maxCoeff()))
        << "seed " << seed;
  }
}

template <int NX, int NU, int N>
void check_against_dense(unsigned seed, int n_bounded_states, int& active, int& inactive) {
  const auto qp = random_qp<NX, NU, N>(seed, true, n_bounded_states);
  // Random boxes produce nearly degenerate bounds (s and z both small), where the primal error
  // scales like sqrt(s*z): 1e-6 agreement needs s*z below ~1e-11.
  swiftlet::control::pampc::RiccatiIpmParams params;
  params.tol_complementarity = 1e-11;
  auto solver = std::make_unique<RiccatiIpm<NX, NU, N>>(params);
  const QpInfo info = solver->solve(qp);
  ASSERT_EQ(info.status, QpStatus::kSolved) << "seed " << seed << " " << to_string(info.status);
  const auto& sol = solver->solution();
  const Kkt r = kkt(qp, sol);
  const auto& p = solver->params();
  EXPECT_LT(r.stationarity, 10 * p.tol_stationarity) << "seed " << seed;
  EXPECT_LT(r.dynamics, 1e-9) << "seed " << seed;
  EXPECT_LT(r.bound_violation, 1e-9) << "seed " << seed;
  EXPECT_LT(r.complementarity, 1e-7) << "seed " << seed;
  EXPECT_GE(r.min_dual, 0.0) << "seed " << seed;
  EXPECT_LE(info.res_stationarity, p.tol_stationarity);
  EXPECT_LE(info.res_complementarity, p.tol_complementarity);

  const Dense d = dense(qp);
  VectorXd w, lambda;
  ASSERT_TRUE(dense_ipm(d, w, lambda)) << "dense reference failed, seed " << seed;
  EXPECT_LT((stack(sol) - w).cwiseAbs().maxCoeff(), 1e-6) << "seed " << seed;
  EXPECT_LT((stack_lambda(sol) - lambda).cwiseAbs().maxCoeff(), 1e-5) << "seed " << seed;

  for (int k = 0; k < N; ++k) {
    for (int i = 0; i < NU; ++i) {
      const bool act = sol.z_u_lo[k][i] > 1e-6 || sol.z_u_hi[k][i] > 1e-6;
      (act ? active : inactive)++;
    }
  }
}

TEST(RiccatiIpm, RandomBoxedSmallMatchesDenseIpm) {
  int active = 0, inactive = 0;
  for (unsigned seed = 100; seed < 150; ++seed) check_against_dense<4, 2, 10>(seed, 2, active, inactive);
  // The boxes must really bind somewhere and not everywhere, or the test proves little.
  EXPECT_GT(active, 50);
  EXPECT_GT(inactive, 50);
}

TEST(RiccatiIpm, RandomBoxedPampcSizeMatchesDenseIpm) {
  int active = 0, inactive = 0;
  for (unsigned seed = 200; seed < 203; ++seed) check_against_dense<10, 4, 20>(seed, 3, active, inactive);
  EXPECT_GT(active, 5);
  EXPECT_GT(inactive, 5);
}

TEST(RiccatiIpm, IterativeRefinementKeepsSolution) {
  swiftlet::control::pampc::RiccatiIpmParams p;
  p.refinement_steps = 2;
  for (unsigned seed = 400; seed < 405; ++seed) {
    const auto qp = random_qp<10, 4, 20>(seed, true, 3);
    RiccatiIpm<10, 4, 20> plain, refined(p);
    ASSERT_TRUE(plain.solve(qp).solved());
    ASSERT_TRUE(refined.solve(qp).solved());
    EXPECT_LT((stack(plain.solution()) - stack(refined.solution())).cwiseAbs().maxCoeff(), 1e-6);
  }
}

TEST(RiccatiIpm, InconsistentBoundsReportedInfeasible) {
  auto qp = random_qp<10, 4, 20>(7, true, 3);
  qp.u_lo[5][1] = qp.u_hi[5][1] + 0.1;
  RiccatiIpm<10, 4, 20> solver;
  EXPECT_EQ(solver.solve(qp).status, QpStatus::kInfeasible);
  qp = random_qp<10, 4, 20>(7, true, 3);
  qp.x_lo[3][9] = kInf;
  EXPECT_EQ(solver.solve(qp).status, QpStatus::kInfeasible);
}

TEST(RiccatiIpm, StateBoundsUnreachableDetectedAsInfeasible) {
  auto qp = random_qp<4, 2, 10>(11, true, 2);
  // x_1 is fixed up to B_0 u_0 with u_0 boxed: a far-away window for x_1 cannot be reached.
  qp.x_lo[1].setConstant(1e3);
  qp.x_hi[1].setConstant(1e3 + 1.0);
  RiccatiIpm<4, 2, 10> solver;
  const QpInfo info = solver.solve(qp);
  EXPECT_EQ(info.status, QpStatus::kInfeasible);  // duals diverge
}

TEST(RiccatiIpm, NonFiniteInputReported) {
  RiccatiIpm<10, 4, 20> solver;
  auto qp = random_qp<10, 4, 20>(8, true, 3);
  qp.A[4](2, 3) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(solver.solve(qp).status, QpStatus::kInvalidInput);
  qp = random_qp<10, 4, 20>(8, true, 3);
  qp.u_hi[0][0] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(solver.solve(qp).status, QpStatus::kInvalidInput);
  qp = random_qp<10, 4, 20>(8, true, 3);
  qp.x0[0] = kInf;
  EXPECT_EQ(solver.solve(qp).status, QpStatus::kInvalidInput);
}

TEST(RiccatiIpm, NonConvexStageReportedAsNumericalFailure) {
  auto qp = random_qp<10, 4, 20>(9, false, 0);
  qp.R[3] = -10.0 * Eigen::Matrix4d::Identity();
  RiccatiIpm<10, 4, 20> solver;
  EXPECT_EQ(solver.solve(qp).status, QpStatus::kNumericalFailure);
}

TEST(RiccatiIpm, IterationBudgetReported) {
  const auto qp = random_qp<10, 4, 20>(10, true, 3);
  swiftlet::control::pampc::RiccatiIpmParams p;
  p.max_iterations = 2;
  RiccatiIpm<10, 4, 20> solver(p);
  const QpInfo info = solver.solve(qp);
  EXPECT_EQ(info.status, QpStatus::kMaxIterations);
  EXPECT_EQ(info.iterations, 2);
}

TEST(RiccatiIpm, WarmStartFromPerturbedProblemNeedsFewerIterations) {
  int warm_total = 0, cold_total = 0;
  for (unsigned seed = 300; seed < 310; ++seed) {
    auto qp = random_qp<10, 4, 20>(seed, true, 3);
    RiccatiIpm<10, 4, 20> solver;
    ASSERT_TRUE(solver.solve(qp).solved());
    const OcpQpSolution<10, 4, 20> previous = solver.solution();
    std::mt19937 rng(seed);
    std::normal_distribution<double> noise(0.0, 1e-3);
    for (int i = 0; i < 10; ++i) qp.x0[i] += noise(rng);
    for (int k = 0; k < 20; ++k)
      for (int i = 0; i < 4; ++i) qp.r[k][i] += noise(rng);
    const QpInfo cold = solver.solve(qp);
    ASSERT_TRUE(cold.solved());
    const VectorXd w_cold = stack(solver.solution());
    const QpInfo warm = solver.solve(qp, previous);
    ASSERT_TRUE(warm.solved()) << to_string(warm.status);
    EXPECT_LT((stack(solver.solution()) - w_cold).cwiseAbs().maxCoeff(), 1e-6);
    EXPECT_LT(warm.iterations, cold.iterations) << "seed " << seed;
    warm_total += warm.iterations;
    cold_total += cold.iterations;
  }
  RecordProperty("warm_iterations", warm_total);
  RecordProperty("cold_iterations", cold_total);
  std::printf("warm %d vs cold %d iterations over 10 problems\n", warm_total, cold_total);
}

TEST(RiccatiIpm, ShiftMovesStagesForward) {
  OcpQpSolution<2, 1, 3> s;
  for (int k = 0; k <= 3; ++k) s.x[k].setConstant(k);
  for (int k = 0; k < 3; ++k) s.u[k].setConstant(10 + k);
  s.shift();
  EXPECT_EQ(s.x[0][0], 1.0);
  EXPECT_EQ(s.x[2][0], 3.0);
  EXPECT_EQ(s.x[3][0], 3.0);
  EXPECT_EQ(s.u[0][0], 11.0);
  EXPECT_EQ(s.u[2][0], 12.0);
}

}  // namespace
