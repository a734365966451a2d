// SPDX-License-Identifier: Apache-2.0
// Structure-exploiting QP solver for the PAMPC (App. B.4, B.6.1): primal-dual interior point
// (Mehrotra predictor-corrector) on the stage-wise OCP of ocp_qp.hpp. Each Newton step is one
// backward Riccati recursion (barrier terms are diagonal Hessian additions on bounded variables)
// and a forward rollout, so a step costs O(N (NX+NU)^3) instead of O((N (NX+NU))^3). Input: an
// OcpQp, optionally a previous (shifted) solution as warm start. Output: primal-dual solution,
// status, iterations and KKT residual norms. Called at the MPC rate (100 Hz) from the RTI loop.
//
// Why our own solver: Debian packages no QP solver for this structure (apt has no qpOASES, HPIPM,
// acados, OSQP or ProxSuite; generic sparse QP solvers would allocate and ignore the stages).
// The thesis used ACADO + qpOASES on a condensed QP (B.6.1). Here: fixed sizes as template
// parameters, all workspace inside the object (no heap after construction), no
// exceptions, warm start from the previous solution. Written from the math (Riccati recursion
// for LQ problems, Mehrotra 1992), in the style of HPIPM's stage-wise IPM.
#pragma once
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include <Eigen/Core>

#include "pipelines/control/pampc/ocp_qp.hpp"

namespace swiftlet::control::pampc {

enum class QpStatus {
  kSolved = 0,
  kMaxIterations,     // iteration budget exhausted; solution is the last iterate
  kInfeasible,        // inconsistent bounds (lo > hi) or duals diverging
  kNumericalFailure,  // Riccati factorization failed (non-convex stage) or non-finite iterate
  kInvalidInput,      // NaN/inf in problem data
};

const char* to_string(QpStatus s);

struct RiccatiIpmParams {
  int max_iterations = 40;
  double tol_stationarity = 1e-8;     // inf-norm of the Lagrangian gradient
  double tol_feasibility = 1e-9;      // inf-norm of dynamics and bound residuals
  double tol_complementarity = 1e-9;  // max_i s_i z_i
  double step_fraction = 0.995;       // fraction-to-boundary factor tau
  double init_slack = 1.0;            // cold start: slacks >= this, duals = this
  double warm_min_slack = 1e-2;       // warm start: slacks and duals floored to this
  double divergence_dual = 1e14;      // |z| above this => declared infeasible
  double regularization = 1e-12;      // added to the Hessian diagonal (semidefinite Q_k)
  int refinement_steps = 0;           // iterative refinement passes per Newton solve (off: the
                                      // dual correction in solve_direction already keeps accuracy)

  template <class V>
  void visit(V& v) {
    v.num("max_iterations", max_iterations, 1, 500, "interior-point iteration budget");
    v.num("tol_stationarity", tol_stationarity, 1e-14, 1.0, "Lagrangian gradient inf-norm");
    v.num("tol_feasibility", tol_feasibility, 1e-14, 1.0, "dynamics/bound residual inf-norm");
    v.num("tol_complementarity", tol_complementarity, 1e-14, 1.0, "max slack*dual product");
    v.num("step_fraction", step_fraction, 0.5, 0.99999, "fraction-to-boundary factor tau");
    v.num("init_slack", init_slack, 1e-6, 1e6, "cold-start slack and dual value");
    v.num("warm_min_slack", warm_min_slack, 1e-12, 1e3, "warm-start floor on slacks and duals");
    v.num("divergence_dual", divergence_dual, 1e3, 1e300, "dual magnitude declared infeasible");
    v.num("regularization", regularization, 0.0, 1e-3, "primal Hessian regularization");
    v.num("refinement_steps", refinement_steps, 0, 5, "iterative refinement passes per solve");
  }
};

struct QpInfo {
  QpStatus status = QpStatus::kMaxIterations;
  int iterations = 0;  // Newton steps taken
  double res_stationarity = std::numeric_limits<double>::infinity();
  double res_dynamics = std::numeric_limits<double>::infinity();
  double res_bounds = std::numeric_limits<double>::infinity();
  double res_complementarity = std::numeric_limits<double>::infinity();  // max_i s_i z_i
  double mu = std::numeric_limits<double>::infinity();  // mean s_i z_i
  bool solved() const { return status == QpStatus::kSolved; }
};

namespace detail {

// Slacks and duals of the box lo <= y <= hi on one n-vector. Open sides carry mask 0, s = 1,
// z = 0 and zero directions, so they never enter the step-length test or the barrier.
template <int n>
struct BoxBlock {
  using Vec = Eigen::Matrix<double, n, 1>;
  Vec lo, hi, m_lo, m_hi;
  Vec s_lo, s_hi, z_lo, z_hi;
  Vec r_lo, r_hi;    // y - lo - s_lo, hi - y - s_hi
  Vec rc_lo, rc_hi;  // right-hand side of the linearized s o z = sigma mu
  Vec ds_lo, ds_hi, dz_lo, dz_hi;

  // Returns false for inconsistent bounds.
  bool set(const Vec& lo_in, const Vec& hi_in) {
    constexpr double kInf = std::numeric_limits<double>::infinity();
    if ((lo_in.array() > hi_in.array()).any() || (lo_in.array() == kInf).any() ||
        (hi_in.array() == -kInf).any()) {
      return false;
    }
    m_lo = (lo_in.array() > -kInf).select(Vec::Ones(), Vec::Zero());
    m_hi = (hi_in.array() < kInf).select(Vec::Ones(), Vec::Zero());
    lo = (m_lo.array() > 0.5).select(lo_in, Vec::Zero());
    hi = (m_hi.array() > 0.5).select(hi_in, Vec::Zero());
    return true;
  }
  void open() {
    m_lo.setZero();
    m_hi.setZero();
    lo.setZero();
    hi.setZero();
    s_lo.setOnes();
    s_hi.setOnes();
    z_lo.setZero();
    z_hi.setZero();
    clear_directions();
  }
  void clear_directions() {
    r_lo.setZero();
    r_hi.setZero();
    rc_lo.setZero();
    rc_hi.setZero();
    ds_lo.setZero();
    ds_hi.setZero();
    dz_lo.setZero();
    dz_hi.setZero();
  }
  // Slacks consistent with y where that keeps them above s_min; duals from z (or z_min).
  void init(const Vec& y, double s_min, const Vec& zl, const Vec& zh, double z_min) {
    const Vec one = Vec::Ones();
    s_lo = (m_lo.array() > 0.5).select((y - lo).cwiseMax(s_min), one);
    s_hi = (m_hi.array() > 0.5).select((hi - y).cwiseMax(s_min), one);
    z_lo = m_lo.cwiseProduct(zl.cwiseMax(z_min));
    z_hi = m_hi.cwiseProduct(zh.cwiseMax(z_min));
    clear_directions();
  }
  int count() const { return static_cast<int>(m_lo.sum() + m_hi.sum()); }
  // Returns the bound residual inf-norm; accumulates sum and max of s o z.
  double residuals(const Vec& y, double& comp_sum, double& comp_max) {
    r_lo = m_lo.cwiseProduct(y - lo - s_lo);
    r_hi = m_hi.cwiseProduct(hi - y - s_hi);
    const Vec cl = m_lo.cwiseProduct(s_lo.cwiseProduct(z_lo));
    const Vec ch = m_hi.cwiseProduct(s_hi.cwiseProduct(z_hi));
    comp_sum += cl.sum() + ch.sum();
    comp_max = std::max(comp_max, std::max(cl.maxCoeff(), ch.maxCoeff()));
    return std::max(r_lo.cwiseAbs().maxCoeff(), r_hi.cwiseAbs().maxCoeff());
  }
  Vec barrier_hessian() const {
    return m_lo.cwiseProduct(z_lo.cwiseQuotient(s_lo)) + m_hi.cwiseProduct(z_hi.cwiseQuotient(s_hi));
  }
  void set_affine_rhs() {
    rc_lo = m_lo.cwiseProduct(s_lo.cwiseProduct(z_lo));
    rc_hi = m_hi.cwiseProduct(s_hi.cwiseProduct(z_hi));
  }
  // Mehrotra corrector: adds the second-order term of the affine step and the centering target.
  void set_corrector_rhs(double sigma_mu) {
    rc_lo = m_lo.cwiseProduct(s_lo.cwiseProduct(z_lo) + ds_lo.cwiseProduct(dz_lo) -
                              Vec::Constant(sigma_mu));
    rc_hi = m_hi.cwiseProduct(s_hi.cwiseProduct(z_hi) + ds_hi.cwiseProduct(dz_hi) -
                              Vec::Constant(sigma_mu));
  }
  // Eliminating ds, dz from the Newton system leaves this term in the gradient of y.
  Vec gradient_term() const {
    return m_lo.cwiseProduct((rc_lo + z_lo.cwiseProduct(r_lo)).cwiseQuotient(s_lo)) -
           m_hi.cwiseProduct((rc_hi + z_hi.cwiseProduct(r_hi)).cwiseQuotient(s_hi));
  }
  void recover(const Vec& dy) {
    ds_lo = m_lo.cwiseProduct(dy + r_lo);
    ds_hi = m_hi.cwiseProduct(r_hi - dy);
    dz_lo = -m_lo.cwiseProduct((rc_lo + z_lo.cwiseProduct(ds_lo)).cwiseQuotient(s_lo));
    dz_hi = -m_hi.cwiseProduct((rc_hi + z_hi.cwiseProduct(ds_hi)).cwiseQuotient(s_hi));
  }
  // Puts the linearized stationarity error e of the step onto the dual of the side with the larger
  // barrier weight. Near convergence ds = dy + r is a difference of O(|y|) numbers divided by a
  // tiny s, so dz from complementarity alone carries errors of z*eps*|y|/s that would stall the
  // stationarity residual; the complementarity error this moves instead is only s*e.
  void absorb(const Vec& e) {
    for (int i = 0; i < n; ++i) {
      const bool lo_side = m_lo[i] > 0.5 && (m_hi[i] < 0.5 || z_lo[i] * s_hi[i] >= z_hi[i] * s_lo[i]);
      if (lo_side) {
        dz_lo[i] += e[i];
      } else if (m_hi[i] > 0.5) {
        dz_hi[i] -= e[i];
      }
    }
  }
  static double ratio(const Vec& v, const Vec& dv, double alpha) {
    for (int i = 0; i < n; ++i) {
      if (dv[i] < 0.0) alpha = std::min(alpha, -v[i] / dv[i]);
    }
    return alpha;
  }
  double max_step(double alpha) const {
    alpha = ratio(s_lo, ds_lo, alpha);
    alpha = ratio(s_hi, ds_hi, alpha);
    alpha = ratio(z_lo, dz_lo, alpha);
    return ratio(z_hi, dz_hi, alpha);
  }
  double comp_after(double alpha) const {
    return m_lo.dot((s_lo + alpha * ds_lo).cwiseProduct(z_lo + alpha * dz_lo)) +
           m_hi.dot((s_hi + alpha * ds_hi).cwiseProduct(z_hi + alpha * dz_hi));
  }
  void take(double alpha) {
    s_lo += alpha * ds_lo;
    s_hi += alpha * ds_hi;
    z_lo += alpha * dz_lo;
    z_hi += alpha * dz_hi;
  }
  double max_dual() const { return std::max(z_lo.maxCoeff(), z_hi.maxCoeff()); }
};

// In-place Cholesky factor of a small fixed-size SPD matrix: reads the lower triangle of M, leaves
// L (M = L L') there and zeros above. Hand-written because Eigen's LLT routes these sizes through
// its blocked dynamic kernels (a third of the factorization time here); right-looking column
// updates keep every access contiguous. False if M is not numerically positive definite.
template <int n>
bool cholesky_lower(Eigen::Matrix<double, n, n>& M) {
  for (int j = 0; j < n; ++j) {
    const double d = M(j, j);
    if (!(d > 0.0)) return false;
    const double ljj = std::sqrt(d);
    M(j, j) = ljj;
    const double inv = 1.0 / ljj;
    for (int i = j + 1; i < n; ++i) M(i, j) *= inv;
    for (int c = j + 1; c < n; ++c) {
      const double lcj = M(c, j);
      for (int i = c; i < n; ++i) M(i, c) -= M(i, j) * lcj;
    }
    for (int i = 0; i < j; ++i) M(i, j) = 0.0;
  }
  return true;
}

}  // namespace detail

template <int NX, int NU, int N>
class RiccatiIpm {
 public:
  using Qp = OcpQp<NX, NU, N>;
  using Solution = OcpQpSolution<NX, NU, N>;
  using VecX = typename Qp::VecX;
  using VecU = typename Qp::VecU;
  using MatXX = typename Qp::MatXX;
  using MatXU = typename Qp::MatXU;
  using MatUX = typename Qp::MatUX;
  using MatUU = typename Qp::MatUU;

  explicit RiccatiIpm(const RiccatiIpmParams& params = {}) : params_(params) {}

  const RiccatiIpmParams& params() const { return params_; }
  void set_params(const RiccatiIpmParams& p) { params_ = p; }

  // Cold start: inputs at the box point nearest 0, states rolled out, multipliers zero.
  QpInfo solve(const Qp& qp) { return run(qp, nullptr); }
  // Warm start from a previous solution (shift it first when the horizon advanced).
  QpInfo solve(const Qp& qp, const Solution& warm) { return run(qp, &warm); }

  // Last iterate (valid after any solve that passed input validation).
  const Solution& solution() const { return sol_; }

  // Tangential predictor (the feedback phase of the MPC): the first-order change (du, dx) of the
  // last solution when x0 moves by dx0, with the active set frozen as the barrier Hessian of the
  // last factorization represents it (active bounds carry z/s >> 1 and stay put). For a QP whose
  // active set does not change this is exact. One backward and one forward sweep, no
  // factorization — unless the last solve converged without one, then it factorizes here once.
  // False if there is no solved QP to expand around or the factorization fails.
  bool sensitivity(const Qp& qp, const VecX& dx0, std::array<VecU, N>& du, std::array<VecX, N + 1>& dx);

 private:
  QpInfo run(const Qp& qp, const Solution* warm);
  bool valid_data(const Qp& qp) const;
  void init_point(const Qp& qp, const Solution* warm);
  // Fills residuals; returns false on a non-finite iterate.
  bool residuals(const Qp& qp, QpInfo& info, double& mu);
  bool factorize(const Qp& qp);
  // Solves the factorized system for gu_, gx_, gb_ into (du, dx, dlam).
  void solve_lq(const Qp& qp, std::array<VecU, N>& du, std::array<VecX, N + 1>& dx,
                std::array<VecX, N>& dlam);
  void solve_direction(const Qp& qp);
  void publish_duals();

  RiccatiIpmParams params_;
  Solution sol_;
  int n_bounds_ = 0;
  bool solved_ = false;      // the last run ended kSolved
  bool factorized_ = false;  // Luu_/Lxu_/Lxx_ belong to the last run's QP

  std::array<detail::BoxBlock<NU>, N> box_u_;
  std::array<detail::BoxBlock<NX>, N + 1> box_x_;  // [0] open

  // Lagrangian gradient (stationarity residual) and dynamics residual A x + B u + b - x+.
  std::array<VecU, N> rd_u_;
  std::array<VecX, N + 1> rd_x_;
  std::array<VecX, N> rb_;

  // Square-root Riccati factorization, shared by predictor, corrector and refinement: per stage
  // the Cholesky factor of [R+Du+B'PB, S+B'PA; (S+B'PA)', Q+Dx+A'PA] = [Luu 0; Lxu Lxx][..]';
  // Lxx Lxx' is the cost-to-go Hessian P_k, so P stays positive semidefinite by construction.
  using MatM = Eigen::Matrix<double, NU + NX, NU + NX>;
  std::array<MatUU, N> Luu_;
  std::array<MatXU, N> Lxu_;
  std::array<MatXX, N + 1> Lxx_;  // Lxx_[N]: Cholesky factor of Q_N + Dx_N
  std::array<VecU, N> Du_;
  std::array<VecX, N + 1> Dx_;

  // Right-hand side of the reduced Newton system and its solution (direction + correction).
  std::array<VecU, N> gu_;
  std::array<VecX, N + 1> gx_;
  std::array<VecX, N> gb_;
  std::array<VecX, N + 1> p_;
  std::array<VecU, N> l_;
  std::array<VecU, N> du_, cu_;
  std::array<VecX, N + 1> dx_, cx_;
  std::array<VecX, N> dlam_, clam_;
};

template <int NX, int NU, int N>
bool RiccatiIpm<NX, NU, N>::valid_data(const Qp& qp) const {
  if (!qp.x0.allFinite()) return false;
  for (int k = 0; k < N; ++k) {
    if (!qp.A[k].allFinite() || !qp.B[k].allFinite() || !qp.b[k].allFinite() ||
        !qp.S[k].allFinite() || !qp.R[k].allFinite() || !qp.r[k].allFinite() ||
        qp.u_lo[k].hasNaN() || qp.u_hi[k].hasNaN()) {
      return false;
    }
  }
  for (int k = 1; k <= N; ++k) {
    if (!qp.Q[k].allFinite() || !qp.q[k].allFinite() || qp.x_lo[k].hasNaN() ||
        qp.x_hi[k].hasNaN()) {
      return false;
    }
  }
  return true;
}

template <int NX, int NU, int N>
void RiccatiIpm<NX, NU, N>::init_point(const Qp& qp, const Solution* warm) {
  const double s0 = warm ? params_.warm_min_slack : params_.init_slack;
  sol_.x[0] = qp.x0;
  if (warm) {
    for (int k = 0; k < N; ++k) {
      sol_.u[k] = warm->u[k];
      sol_.x[k + 1] = warm->x[k + 1];
      sol_.lambda[k] = warm->lambda[k];
      box_u_[k].init(sol_.u[k], s0, warm->z_u_lo[k], warm->z_u_hi[k], s0);
    }
    for (int k = 1; k <= N; ++k) {
      box_x_[k].init(sol_.x[k], s0, warm->z_x_lo[k], warm->z_x_hi[k], s0);
    }
    return;
  }
  const VecU zu = VecU::Zero();
  const VecX zx = VecX::Zero();
  for (int k = 0; k < N; ++k) {
    const auto& bu = box_u_[k];
    // Midpoint of a closed box, else the point of the half-open box nearest zero.
    for (int i = 0; i < NU; ++i) {
      const bool has_lo = bu.m_lo[i] > 0.5, has_hi = bu.m_hi[i] > 0.5;
      double u = 0.0;
      if (has_lo && has_hi) {
        u = 0.5 * (bu.lo[i] + bu.hi[i]);
      } else if (has_lo) {
        u = std::max(u, bu.lo[i]);
      } else if (has_hi) {
        u = std::min(u, bu.hi[i]);
      }
      sol_.u[k][i] = u;
    }
    sol_.x[k + 1] = qp.A[k].lazyProduct(sol_.x[k]) + qp.B[k].lazyProduct(sol_.u[k]) + qp.b[k];
    sol_.lambda[k].setZero();
    box_u_[k].init(sol_.u[k], s0, zu, zu, s0);
  }
  for (int k = 1; k <= N; ++k) box_x_[k].init(sol_.x[k], s0, zx, zx, s0);
}

template <int NX, int NU, int N>
bool RiccatiIpm<NX, NU, N>::residuals(const Qp& qp, QpInfo& info, double& mu) {
  double stat = 0.0, dyn = 0.0, bnd = 0.0, comp_sum = 0.0, comp_max = 0.0;
  for (int k = 0; k < N; ++k) {
    const auto& bu = box_u_[k];
    rd_u_[k] = qp.R[k].lazyProduct(sol_.u[k]) + qp.S[k].lazyProduct(sol_.x[k]) + qp.r[k] +
               qp.B[k].transpose().lazyProduct(sol_.lambda[k]) -
               bu.z_lo + bu.z_hi;
    rb_[k] = qp.A[k].lazyProduct(sol_.x[k]) + qp.B[k].lazyProduct(sol_.u[k]) + qp.b[k] - sol_.x[k + 1];
    stat = std::max(stat, rd_u_[k].cwiseAbs().maxCoeff());
    dyn = std::max(dyn, rb_[k].cwiseAbs().maxCoeff());
    bnd = std::max(bnd, box_u_[k].residuals(sol_.u[k], comp_sum, comp_max));
  }
  for (int k = 1; k <= N; ++k) {
    const auto& bx = box_x_[k];
    rd_x_[k] = qp.Q[k].lazyProduct(sol_.x[k]) + qp.q[k] - sol_.lambda[k - 1] - bx.z_lo + bx.z_hi;
    if (k < N) {
      rd_x_[k] += qp.S[k].transpose().lazyProduct(sol_.u[k]) +
                  qp.A[k].transpose().lazyProduct(sol_.lambda[k]);
    }
    stat = std::max(stat, rd_x_[k].cwiseAbs().maxCoeff());
    bnd = std::max(bnd, box_x_[k].residuals(sol_.x[k], comp_sum, comp_max));
  }
  info.res_stationarity = stat;
  info.res_dynamics = dyn;
  info.res_bounds = bnd;
  info.res_complementarity = comp_max;
  mu = n_bounds_ > 0 ? comp_sum / n_bounds_ : 0.0;
  info.mu = mu;
  return std::isfinite(stat + dyn + bnd + comp_sum);
}

// Backward square-root Riccati recursion on the Newton system with the barrier Hessian added
// to Q_k, R_k. x_0 is fixed, so stage 0 needs only its input block. Per stage: L' [B A] with L
// the (lower) factor of P_{k+1}, so that [B A]' P [B A] = (L'[B A])' (L'[B A]); only the lower
// triangle of the stage matrix is formed, as the Cholesky reads no more.
template <int NX, int NU, int N>
bool RiccatiIpm<NX, NU, N>::factorize(const Qp& qp) {
  constexpr int NM = NU + NX;
  const double reg = params_.regularization;
  for (int k = 0; k < N; ++k) Du_[k] = box_u_[k].barrier_hessian();
  for (int k = 1; k <= N; ++k) Dx_[k] = box_x_[k].barrier_hessian();
  MatXX PN = qp.Q[N];
  PN.diagonal() += Dx_[N] + VecX::Constant(reg);
  if (!detail::cholesky_lower(PN)) return false;
  Lxx_[N] = PN;
  Eigen::Matrix<double, NX, NM> BA, LBA;
  MatM M;
  for (int k = N - 1; k >= 0; --k) {
    const MatXX& L = Lxx_[k + 1];
    const int cols = k == 0 ? NU : NM;  // stage 0: inputs only
    BA.template leftCols<NU>() = qp.B[k];
    if (k > 0) BA.template rightCols<NX>() = qp.A[k];
    // LBA = L' BA, using that L' is upper triangular.
    for (int c = 0; c < cols; ++c) {
      for (int i = 0; i < NX; ++i) {
        double acc = 0.0;
        for (int j = i; j < NX; ++j) acc += L(j, i) * BA(j, c);
        LBA(i, c) = acc;
      }
    }
    if (k == 0) {
      MatUU Ruu = qp.R[0];
      Ruu.noalias() += LBA.template leftCols<NU>().transpose().lazyProduct(LBA.template leftCols<NU>());
      Ruu.diagonal() += Du_[0] + VecU::Constant(reg);
      if (!detail::cholesky_lower(Ruu)) return false;
      Luu_[0] = Ruu;
      break;
    }
    M.template topLeftCorner<NU, NU>() = qp.R[k];
    M.template bottomLeftCorner<NX, NU>() = qp.S[k].transpose();
    M.template bottomRightCorner<NX, NX>() = qp.Q[k];
    for (int j = 0; j < NM; ++j) {
      for (int i = j; i < NM; ++i) M(i, j) += LBA.col(i).dot(LBA.col(j));
    }
    M.diagonal().template head<NU>() += Du_[k];
    M.diagonal().template tail<NX>() += Dx_[k];
    M.diagonal().array() += reg;
    if (!detail::cholesky_lower(M)) return false;
    Luu_[k] = M.template topLeftCorner<NU, NU>();
    Lxu_[k] = M.template bottomLeftCorner<NX, NU>();
    Lxx_[k] = M.template bottomRightCorner<NX, NX>();
  }
  return true;
}

// min 1/2 d' H_barrier d + g' d  s.t. dx_{k+1} = A dx_k + B du_k + gb_k, dx_0 = 0, using
// K_k = -Luu^-T Lxu^T and k_k = -Luu^-T Luu^-1 ru.
template <int NX, int NU, int N>
void RiccatiIpm<NX, NU, N>::solve_lq(const Qp& qp, std::array<VecU, N>& du,
                                     std::array<VecX, N + 1>& dx, std::array<VecX, N>& dlam) {
  p_[N] = gx_[N];
  for (int k = N - 1; k >= 0; --k) {
    const VecX Ltb = Lxx_[k + 1].transpose().lazyProduct(gb_[k]);
    const VecX v = Lxx_[k + 1].lazyProduct(Ltb) + p_[k + 1];
    VecU ru = gu_[k];
    ru.noalias() += qp.B[k].transpose().lazyProduct(v);
    l_[k] = Luu_[k].template triangularView<Eigen::Lower>().solve(ru);
    if (k > 0) {
      p_[k] = gx_[k];
      p_[k].noalias() += qp.A[k].transpose().lazyProduct(v);
      p_[k].noalias() -= Lxu_[k].lazyProduct(l_[k]);
    }
  }
  dx[0].setZero();
  for (int k = 0; k < N; ++k) {
    VecU t = l_[k];
    if (k > 0) t.noalias() += Lxu_[k].transpose().lazyProduct(dx[k]);
    du[k] = -Luu_[k].transpose().template triangularView<Eigen::Upper>().solve(t);
    dx[k + 1] = gb_[k];
    dx[k + 1].noalias() += qp.A[k].lazyProduct(dx[k]);
    dx[k + 1].noalias() += qp.B[k].lazyProduct(du[k]);
    const VecX Ltx = Lxx_[k + 1].transpose().lazyProduct(dx[k + 1]);
    dlam[k] = p_[k + 1];
    dlam[k].noalias() += Lxx_[k + 1].lazyProduct(Ltx);
  }
}

template <int NX, int NU, int N>
void RiccatiIpm<NX, NU, N>::solve_direction(const Qp& qp) {
  for (int k = 0; k < N; ++k) {
    gu_[k] = rd_u_[k] + box_u_[k].gradient_term();
    gb_[k] = rb_[k];
  }
  for (int k = 1; k <= N; ++k) gx_[k] = rd_x_[k] + box_x_[k].gradient_term();
  solve_lq(qp, du_, dx_, dlam_);
  // Iterative refinement: with barrier terms of 1e10 and more near convergence the factorization
  // loses digits; the residual of the reduced system, evaluated directly, recovers them.
  for (int it = 0; it < params_.refinement_steps; ++it) {
    for (int k = 0; k < N; ++k) {
      VecU eu = rd_u_[k] + box_u_[k].gradient_term() + Du_[k].cwiseProduct(du_[k]);
      eu.noalias() += qp.R[k].lazyProduct(du_[k]);
      eu.noalias() += qp.B[k].transpose().lazyProduct(dlam_[k]);
      if (k > 0) eu.noalias() += qp.S[k].lazyProduct(dx_[k]);
      gu_[k] = eu;
      VecX eb = rb_[k] - dx_[k + 1];
      eb.noalias() += qp.A[k].lazyProduct(dx_[k]);
      eb.noalias() += qp.B[k].lazyProduct(du_[k]);
      gb_[k] = eb;
    }
    for (int k = 1; k <= N; ++k) {
      VecX ex = rd_x_[k] + box_x_[k].gradient_term() + Dx_[k].cwiseProduct(dx_[k]) - dlam_[k - 1];
      ex.noalias() += qp.Q[k].lazyProduct(dx_[k]);
      if (k < N) {
        ex.noalias() += qp.S[k].transpose().lazyProduct(du_[k]);
        ex.noalias() += qp.A[k].transpose().lazyProduct(dlam_[k]);
      }
      gx_[k] = ex;
    }
    solve_lq(qp, cu_, cx_, clam_);
    for (int k = 0; k < N; ++k) {
      du_[k] += cu_[k];
      dx_[k + 1] += cx_[k + 1];
      dlam_[k] += clam_[k];
    }
  }
  for (int k = 0; k < N; ++k) {
    auto& bu = box_u_[k];
    bu.recover(du_[k]);
    VecU eu = rd_u_[k] - bu.dz_lo + bu.dz_hi;
    eu.noalias() += qp.R[k].lazyProduct(du_[k]);
    eu.noalias() += qp.B[k].transpose().lazyProduct(dlam_[k]);
    if (k > 0) eu.noalias() += qp.S[k].lazyProduct(dx_[k]);
    bu.absorb(eu);
  }
  for (int k = 1; k <= N; ++k) {
    auto& bx = box_x_[k];
    bx.recover(dx_[k]);
    VecX ex = rd_x_[k] - bx.dz_lo + bx.dz_hi - dlam_[k - 1];
    ex.noalias() += qp.Q[k].lazyProduct(dx_[k]);
    if (k < N) {
      ex.noalias() += qp.S[k].transpose().lazyProduct(du_[k]);
      ex.noalias() += qp.A[k].transpose().lazyProduct(dlam_[k]);
    }
    bx.absorb(ex);
  }
}

template <int NX, int NU, int N>
bool RiccatiIpm<NX, NU, N>::sensitivity(const Qp& qp, const VecX& dx0, std::array<VecU, N>& du,
                                        std::array<VecX, N + 1>& dx) {
  if (!solved_ || !dx0.allFinite()) return false;
  if (!factorized_) {
    if (!factorize(qp)) return false;
    factorized_ = true;
  }
  // Moving x0 by dx0 changes only stage 0's residuals: the input gradient by S_0 dx0 and the
  // dynamics defect by A_0 dx0; the Newton step for these residuals is the predictor.
  for (int k = 0; k < N; ++k) {
    gu_[k].setZero();
    gb_[k].setZero();
  }
  for (int k = 1; k <= N; ++k) gx_[k].setZero();
  gu_[0].noalias() = qp.S[0].lazyProduct(dx0);
  gb_[0].noalias() = qp.A[0].lazyProduct(dx0);
  solve_lq(qp, du, dx, clam_);
  dx[0] = dx0;
  return true;
}

template <int NX, int NU, int N>
void RiccatiIpm<NX, NU, N>::publish_duals() {
  for (int k = 0; k < N; ++k) {
    sol_.z_u_lo[k] = box_u_[k].z_lo;
    sol_.z_u_hi[k] = box_u_[k].z_hi;
  }
  for (int k = 0; k <= N; ++k) {
    sol_.z_x_lo[k] = box_x_[k].z_lo;
    sol_.z_x_hi[k] = box_x_[k].z_hi;
  }
}

template <int NX, int NU, int N>
QpInfo RiccatiIpm<NX, NU, N>::run(const Qp& qp, const Solution* warm) {
  QpInfo info;
  solved_ = false;
  factorized_ = false;
  if (!valid_data(qp) || (warm && !warm->x[N].allFinite())) {
    info.status = QpStatus::kInvalidInput;
    return info;
  }
  n_bounds_ = 0;
  box_x_[0].open();
  for (int k = 0; k < N; ++k) {
    if (!box_u_[k].set(qp.u_lo[k], qp.u_hi[k]) || !box_x_[k + 1].set(qp.x_lo[k + 1], qp.x_hi[k + 1])) {
      info.status = QpStatus::kInfeasible;
      return info;
    }
    n_bounds_ += box_u_[k].count() + box_x_[k + 1].count();
  }
  init_point(qp, warm);

  for (int it = 0;; ++it) {
    double mu = 0.0;
    info.iterations = it;
    if (!residuals(qp, info, mu)) {
      info.status = QpStatus::kNumericalFailure;
      break;
    }
    if (info.res_stationarity <= params_.tol_stationarity && info.res_dynamics <= params_.tol_feasibility &&
        info.res_bounds <= params_.tol_feasibility &&
        info.res_complementarity <= params_.tol_complementarity) {
      info.status = QpStatus::kSolved;
      break;
    }
    if (it >= params_.max_iterations) {
      info.status = QpStatus::kMaxIterations;
      break;
    }
    factorized_ = factorize(qp);
    if (!factorized_) {
      info.status = QpStatus::kNumericalFailure;
      break;
    }
    double alpha = 1.0;
    if (n_bounds_ > 0) {
      // Predictor: pure Newton (affine-scaling) step towards s o z = 0.
      for (auto& b : box_u_) b.set_affine_rhs();
      for (int k = 1; k <= N; ++k) box_x_[k].set_affine_rhs();
      solve_direction(qp);
      double alpha_aff = 1.0;
      for (const auto& b : box_u_) alpha_aff = b.max_step(alpha_aff);
      for (int k = 1; k <= N; ++k) alpha_aff = box_x_[k].max_step(alpha_aff);
      double comp_aff = 0.0;
      for (const auto& b : box_u_) comp_aff += b.comp_after(alpha_aff);
      for (int k = 1; k <= N; ++k) comp_aff += box_x_[k].comp_after(alpha_aff);
      const double ratio = mu > 0.0 ? comp_aff / n_bounds_ / mu : 0.0;
      const double sigma = std::clamp(ratio * ratio * ratio, 0.0, 1.0);
      // Corrector with centering, reusing the factorization.
      for (auto& b : box_u_) b.set_corrector_rhs(sigma * mu);
      for (int k = 1; k <= N; ++k) box_x_[k].set_corrector_rhs(sigma * mu);
      solve_direction(qp);
      double alpha_max = 1.0 / params_.step_fraction;
      for (const auto& b : box_u_) alpha_max = b.max_step(alpha_max);
      for (int k = 1; k <= N; ++k) alpha_max = box_x_[k].max_step(alpha_max);
      alpha = std::min(1.0, params_.step_fraction * alpha_max);
    } else {
      solve_direction(qp);
    }
    for (int k = 0; k < N; ++k) {
      sol_.u[k] += alpha * du_[k];
      sol_.x[k + 1] += alpha * dx_[k + 1];
      sol_.lambda[k] += alpha * dlam_[k];
      box_u_[k].take(alpha);
      box_x_[k + 1].take(alpha);
    }
    double zmax = 0.0;
    for (const auto& b : box_u_) zmax = std::max(zmax, b.max_dual());
    for (int k = 1; k <= N; ++k) zmax = std::max(zmax, box_x_[k].max_dual());
    if (zmax > params_.divergence_dual) {
      info.iterations = it + 1;
      info.status = QpStatus::kInfeasible;
      break;
    }
  }
  publish_duals();
  solved_ = info.solved();
  return info;
}

// The PAMPC instance (p, q, v; c, omega_B; N = 20) is compiled once in riccati_ipm.cpp.
extern template class RiccatiIpm<10, 4, 20>;
using PampcQp = OcpQp<10, 4, 20>;
using PampcQpSolution = OcpQpSolution<10, 4, 20>;
using PampcQpSolver = RiccatiIpm<10, 4, 20>;

}  // namespace swiftlet::control::pampc
