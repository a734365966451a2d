// SPDX-License-Identifier: Apache-2.0
#include "pampc_nlp.hpp"

#include <cstddef>

#include <IpIpoptApplication.hpp>
#include <IpSolveStatistics.hpp>

namespace swiftlet::control::pampc::reference {

namespace {

constexpr int kNxu = kNx + kNu;
constexpr int kStageHessianEntries = kNxu * (kNxu + 1) / 2;  // lower triangle of one stage block
constexpr int kJacobianEntries = kNx + kN * (kNx + kNx * kNx + kNx * kNu);
constexpr int kHessianEntries = kN * kStageHessianEntries + kNx;
constexpr double kFdStep = 1e-5;  // central differences of an exact gradient: O(h^2) ~ 1e-10

size_t at(int i) { return static_cast<size_t>(i); }

// Variable indices of stage k's block [x_k; u_k], increasing (all u after all x).
std::array<int, kNxu> stage_indices(int k) {
  std::array<int, kNxu> idx{};
  for (int i = 0; i < kNx; ++i) idx[at(i)] = PampcNlp::ix(k) + i;
  for (int j = 0; j < kNu; ++j) idx[at(kNx + j)] = PampcNlp::iu(k) + j;
  return idx;
}

}  // namespace

Trajectory PampcNlp::unpack(const double* z) {
  Trajectory t;
  for (int k = 0; k <= kN; ++k) t.x[at(k)] = Eigen::Map<const StateVec>(z + ix(k));
  for (int k = 0; k < kN; ++k) t.u[at(k)] = Eigen::Map<const InputVec>(z + iu(k));
  return t;
}

void PampcNlp::pack(const Trajectory& t, double* z) {
  for (int k = 0; k <= kN; ++k) Eigen::Map<StateVec>(z + ix(k)) = t.x[at(k)];
  for (int k = 0; k < kN; ++k) Eigen::Map<InputVec>(z + iu(k)) = t.u[at(k)];
}

double PampcNlp::objective(const Trajectory& t) const {
  double f = 0.0;
  for (int k = 0; k < kN; ++k) {
    f += model_.stage_cost(t.x[at(k)], t.u[at(k)], problem_.refs[at(k)], problem_.stage_weights);
  }
  MatrixXX Q;
  StateVec q;
  f += model_.linearize_terminal(t.x[at(kN)], problem_.refs[at(kN)].x_ref, problem_.terminal_q_x, Q, q);
  return f;
}

void PampcNlp::gradient(const Trajectory& t, double* grad) const {
  StageQp qp;
  for (int k = 0; k < kN; ++k) {
    model_.linearize_stage(t.x[at(k)], t.u[at(k)], t.x[at(k + 1)], problem_.refs[at(k)], problem_.stage_weights, qp);
    Eigen::Map<StateVec>(grad + ix(k)) = qp.q;
    Eigen::Map<InputVec>(grad + iu(k)) = qp.r;
  }
  MatrixXX Q;
  StateVec q;
  model_.linearize_terminal(t.x[at(kN)], problem_.refs[at(kN)].x_ref, problem_.terminal_q_x, Q, q);
  Eigen::Map<StateVec>(grad + ix(kN)) = q;
}

void PampcNlp::constraints(const Trajectory& t, double* g) const {
  Eigen::Map<StateVec> g0(g);
  g0 = t.x[0] - problem_.x0;
  for (int k = 0; k < kN; ++k) {
    Eigen::Map<StateVec>(g + (k + 1) * kNx) = t.x[at(k + 1)] - model_.rk4(t.x[at(k)], t.u[at(k)]);
  }
}

bool PampcNlp::get_nlp_info(Ipopt::Index& n, Ipopt::Index& m, Ipopt::Index& nnz_jac_g, Ipopt::Index& nnz_h_lag,
                            IndexStyleEnum& index_style) {
  n = kNumVars;
  m = kNumCons;
  nnz_jac_g = kJacobianEntries;
  nnz_h_lag = kHessianEntries;
  index_style = C_STYLE;
  return true;
}

bool PampcNlp::get_bounds_info(Ipopt::Index n, Ipopt::Number* x_l, Ipopt::Number* x_u, Ipopt::Index m,
                               Ipopt::Number* g_l, Ipopt::Number* g_u) {
  if (n != kNumVars || m != kNumCons) return false;
  constexpr double kOpen = 1e19;  // Ipopt's default "no bound"
  for (int i = 0; i < n; ++i) {
    x_l[i] = -kOpen;
    x_u[i] = kOpen;
  }
  const PampcModelParams& p = model_.params();
  for (int k = 0; k < kN; ++k) {
    x_l[iu(k)] = p.c_min_mps2;
    x_u[iu(k)] = p.c_max_mps2;
    for (int i = 0; i < 3; ++i) {
      x_l[iu(k) + 1 + i] = -p.omega_max_radps(i);
      x_u[iu(k) + 1 + i] = p.omega_max_radps(i);
    }
  }
  // B.13 on every stage after the (fixed) first one.
  for (int k = 1; k <= kN; ++k) {
    for (int i = 7; i < kNx; ++i) {
      x_l[ix(k) + i] = -p.v_max_mps;
      x_u[ix(k) + i] = p.v_max_mps;
    }
  }
  for (int i = 0; i < m; ++i) {
    g_l[i] = 0.0;
    g_u[i] = 0.0;
  }
  return true;
}

bool PampcNlp::get_starting_point(Ipopt::Index n, bool init_x, Ipopt::Number* x, bool init_z, Ipopt::Number*,
                                  Ipopt::Number*, Ipopt::Index, bool init_lambda, Ipopt::Number*) {
  if (n != kNumVars || init_z || init_lambda) return false;
  if (init_x) pack(problem_.guess, x);
  return true;
}

bool PampcNlp::eval_f(Ipopt::Index n, const Ipopt::Number* x, bool, Ipopt::Number& obj_value) {
  if (n != kNumVars) return false;
  obj_value = objective(unpack(x));
  return true;
}

bool PampcNlp::eval_grad_f(Ipopt::Index n, const Ipopt::Number* x, bool, Ipopt::Number* grad_f) {
  if (n != kNumVars) return false;
  gradient(unpack(x), grad_f);
  return true;
}

bool PampcNlp::eval_g(Ipopt::Index n, const Ipopt::Number* x, bool, Ipopt::Index m, Ipopt::Number* g) {
  if (n != kNumVars || m != kNumCons) return false;
  constraints(unpack(x), g);
  return true;
}

bool PampcNlp::eval_jac_g(Ipopt::Index n, const Ipopt::Number* x, bool, Ipopt::Index m, Ipopt::Index nele_jac,
                          Ipopt::Index* iRow, Ipopt::Index* jCol, Ipopt::Number* values) {
  if (n != kNumVars || m != kNumCons || nele_jac != kJacobianEntries) return false;
  int e = 0;
  if (values == nullptr) {
    for (int i = 0; i < kNx; ++i, ++e) {
      iRow[e] = i;
      jCol[e] = ix(0) + i;
    }
    for (int k = 0; k < kN; ++k) {
      const int row = (k + 1) * kNx;
      for (int i = 0; i < kNx; ++i) {
        iRow[e] = row + i;
        jCol[e] = ix(k + 1) + i;
        ++e;
        for (int j = 0; j < kNx; ++j, ++e) {
          iRow[e] = row + i;
          jCol[e] = ix(k) + j;
        }
        for (int j = 0; j < kNu; ++j, ++e) {
          iRow[e] = row + i;
          jCol[e] = iu(k) + j;
        }
      }
    }
    return e == kJacobianEntries;
  }
  const Trajectory t = unpack(x);
  for (int i = 0; i < kNx; ++i) values[e++] = 1.0;
  StateVec x_next;
  MatrixXX A;
  MatrixXU B;
  for (int k = 0; k < kN; ++k) {
    model_.rk4(t.x[at(k)], t.u[at(k)], x_next, A, B);
    for (int i = 0; i < kNx; ++i) {
      values[e++] = 1.0;
      for (int j = 0; j < kNx; ++j) values[e++] = -A(i, j);
      for (int j = 0; j < kNu; ++j) values[e++] = -B(i, j);
    }
  }
  return e == kJacobianEntries;
}

Eigen::Matrix<double, kNxu, 1> PampcNlp::stage_lagrangian_gradient(int k, const StateVec& x, const InputVec& u,
                                                                   double sigma, const StateVec& lambda_k) const {
  StageQp qp;
  model_.linearize_stage(x, u, x, problem_.refs[at(k)], problem_.stage_weights, qp);
  Eigen::Matrix<double, kNxu, 1> g;
  g.head<kNx>() = sigma * qp.q - qp.A.transpose() * lambda_k;
  g.tail<kNu>() = sigma * qp.r - qp.B.transpose() * lambda_k;
  return g;
}

bool PampcNlp::eval_h(Ipopt::Index n, const Ipopt::Number* x, bool, Ipopt::Number obj_factor, Ipopt::Index m,
                      const Ipopt::Number* lambda, bool, Ipopt::Index nele_hess, Ipopt::Index* iRow,
                      Ipopt::Index* jCol, Ipopt::Number* values) {
  if (n != kNumVars || m != kNumCons || nele_hess != kHessianEntries) return false;
  int e = 0;
  if (values == nullptr) {
    for (int k = 0; k < kN; ++k) {
      const std::array<int, kNxu> idx = stage_indices(k);
      for (int a = 0; a < kNxu; ++a) {
        for (int b = 0; b <= a; ++b, ++e) {
          iRow[e] = idx[at(a)];
          jCol[e] = idx[at(b)];
        }
      }
    }
    for (int i = 0; i < kNx; ++i, ++e) {
      iRow[e] = ix(kN) + i;
      jCol[e] = ix(kN) + i;
    }
    return e == kHessianEntries;
  }
  const Trajectory t = unpack(x);
  for (int k = 0; k < kN; ++k) {
    const StateVec lambda_k = Eigen::Map<const StateVec>(lambda + (k + 1) * kNx);
    Eigen::Matrix<double, kNxu, 1> xu;
    xu << t.x[at(k)], t.u[at(k)];
    Eigen::Matrix<double, kNxu, kNxu> H;
    for (int j = 0; j < kNxu; ++j) {
      Eigen::Matrix<double, kNxu, 1> hi = xu, lo = xu;
      hi(j) += kFdStep;
      lo(j) -= kFdStep;
      H.col(j) = (stage_lagrangian_gradient(k, hi.head<kNx>(), hi.tail<kNu>(), obj_factor, lambda_k) -
                  stage_lagrangian_gradient(k, lo.head<kNx>(), lo.tail<kNu>(), obj_factor, lambda_k)) /
                 (2.0 * kFdStep);
    }
    for (int a = 0; a < kNxu; ++a) {
      for (int b = 0; b <= a; ++b) values[e++] = 0.5 * (H(a, b) + H(b, a));
    }
  }
  for (int i = 0; i < kNx; ++i) values[e++] = obj_factor * problem_.terminal_q_x(i);
  return e == kHessianEntries;
}

void PampcNlp::finalize_solution(Ipopt::SolverReturn, Ipopt::Index n, const Ipopt::Number* x,
                                 const Ipopt::Number*, const Ipopt::Number*, Ipopt::Index, const Ipopt::Number*,
                                 const Ipopt::Number*, Ipopt::Number obj_value, const Ipopt::IpoptData*,
                                 Ipopt::IpoptCalculatedQuantities*) {
  if (n == kNumVars) solution_ = unpack(x);
  solution_objective_ = obj_value;
}

IpoptOutcome solve_with_ipopt(const PampcModel& model, const PampcProblem& problem, Hessian hessian, double tol) {
  PampcNlp* raw = new PampcNlp(model, problem);
  const Ipopt::SmartPtr<Ipopt::TNLP> nlp = raw;  // owns raw
  const Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  app->Options()->SetIntegerValue("print_level", 0);
  app->Options()->SetStringValue("sb", "yes");  // no banner
  app->Options()->SetNumericValue("tol", tol);
  app->Options()->SetNumericValue("constr_viol_tol", tol);
  app->Options()->SetNumericValue("dual_inf_tol", tol);
  app->Options()->SetNumericValue("compl_inf_tol", tol);
  // Exactly the boxes of B.11-B.13: no relaxation of the bounds.
  app->Options()->SetNumericValue("bound_relax_factor", 0.0);
  app->Options()->SetIntegerValue("max_iter", 3000);
  app->Options()->SetStringValue("hessian_approximation",
                                 hessian == Hessian::kLimitedMemory ? "limited-memory" : "exact");
  IpoptOutcome out;
  out.status = app->Initialize();
  if (out.status != Ipopt::Solve_Succeeded) return out;
  out.status = app->OptimizeTNLP(nlp);
  out.solution = raw->solution();
  out.objective = raw->solution_objective();
  if (Ipopt::IsValid(app->Statistics())) out.iterations = app->Statistics()->IterationCount();
  return out;
}

}  // namespace swiftlet::control::pampc::reference
