// SPDX-License-Identifier: Apache-2.0
// The PAMPC's nonlinear program written out in full for Ipopt (App. B.4): variables x_0..x_N and
// u_0..u_{N-1}, cost (B.10) = sum_k stage_cost(x_k, u_k) + 1/2 (x_N - x_ref)' Q_x,N (x_N - x_ref),
// equality constraints x_0 = x0 and x_{k+1} = RK4(x_k, u_k) (multiple shooting, B.3), bounds
// (B.11)-(B.12) on every u_k and (B.13) on v_k for k >= 1. This is the problem whose KKT point the
// SQP real-time iterations of PampcRti converge to; every value and derivative comes from
// PampcModel, so the reference checks the RTI loop (linearization, QP, update), not the model.
// Test-only: nothing outside tests/ links Ipopt.
#pragma once
#include <array>
#include <string>

#include <IpTNLP.hpp>

#include "pipelines/control/pampc/pampc_model.hpp"
#include "pipelines/control/pampc/pampc_rti.hpp"

namespace swiftlet::control::pampc::reference {

inline constexpr int kN = kHorizon;

struct Trajectory {
  std::array<StateVec, kN + 1> x{};
  std::array<InputVec, kN> u{};
};

// One instance of the NLP: initial state, references of stages 0..N, weights as PampcRti uses
// them (stage weights for k < N, terminal state weights for N) and the starting guess.
struct PampcProblem {
  StateVec x0 = StateVec::Zero();
  std::array<StageReference, kN + 1> refs{};
  StageWeights stage_weights;
  StateVec terminal_q_x = StateVec::Zero();
  Trajectory guess;
};

// Ipopt's Hessian of the Lagrangian: L-BFGS, or central differences of the exact Lagrangian
// gradient per stage (each stage's block only couples its own x_k, u_k).
enum class Hessian { kLimitedMemory, kFiniteDifference };

struct IpoptOutcome {
  Ipopt::ApplicationReturnStatus status = Ipopt::Internal_Error;
  Trajectory solution;
  double objective = 0.0;
  int iterations = 0;
};

class PampcNlp : public Ipopt::TNLP {
 public:
  static constexpr int kNumVars = (kN + 1) * kNx + kN * kNu;
  static constexpr int kNumCons = (kN + 1) * kNx;
  static constexpr int ix(int k) { return k * kNx; }
  static constexpr int iu(int k) { return (kN + 1) * kNx + k * kNu; }

  PampcNlp(const PampcModel& model, const PampcProblem& problem) : model_(model), problem_(problem) {}

  static Trajectory unpack(const double* z);
  static void pack(const Trajectory& t, double* z);

  double objective(const Trajectory& t) const;
  // d objective / d[x; u] in the variable layout (from linearize_stage / linearize_terminal).
  void gradient(const Trajectory& t, double* grad) const;
  // g = [x_0 - x0; x_{k+1} - RK4(x_k, u_k) for k < N].
  void constraints(const Trajectory& t, double* g) const;

  bool get_nlp_info(Ipopt::Index& n, Ipopt::Index& m, Ipopt::Index& nnz_jac_g, Ipopt::Index& nnz_h_lag,
                    IndexStyleEnum& index_style) override;
  bool get_bounds_info(Ipopt::Index n, Ipopt::Number* x_l, Ipopt::Number* x_u, Ipopt::Index m,
                       Ipopt::Number* g_l, Ipopt::Number* g_u) override;
  bool get_starting_point(Ipopt::Index n, bool init_x, Ipopt::Number* x, bool init_z, Ipopt::Number* z_L,
                          Ipopt::Number* z_U, Ipopt::Index m, bool init_lambda, Ipopt::Number* lambda) override;
  bool eval_f(Ipopt::Index n, const Ipopt::Number* x, bool new_x, Ipopt::Number& obj_value) override;
  bool eval_grad_f(Ipopt::Index n, const Ipopt::Number* x, bool new_x, Ipopt::Number* grad_f) override;
  bool eval_g(Ipopt::Index n, const Ipopt::Number* x, bool new_x, Ipopt::Index m, Ipopt::Number* g) override;
  bool eval_jac_g(Ipopt::Index n, const Ipopt::Number* x, bool new_x, Ipopt::Index m, Ipopt::Index nele_jac,
                  Ipopt::Index* iRow, Ipopt::Index* jCol, Ipopt::Number* values) override;
  bool eval_h(Ipopt::Index n, const Ipopt::Number* x, bool new_x, Ipopt::Number obj_factor, Ipopt::Index m,
              const Ipopt::Number* lambda, bool new_lambda, Ipopt::Index nele_hess, Ipopt::Index* iRow,
              Ipopt::Index* jCol, Ipopt::Number* values) override;
  void finalize_solution(Ipopt::SolverReturn status, Ipopt::Index n, const Ipopt::Number* x,
                         const Ipopt::Number* z_L, const Ipopt::Number* z_U, Ipopt::Index m,
                         const Ipopt::Number* g, const Ipopt::Number* lambda, Ipopt::Number obj_value,
                         const Ipopt::IpoptData* ip_data, Ipopt::IpoptCalculatedQuantities* ip_cq) override;

  const Trajectory& solution() const { return solution_; }
  double solution_objective() const { return solution_objective_; }

 private:
  // Gradient of sigma * stage_cost_k - lambda_k' RK4(x_k, u_k) w.r.t. [x_k; u_k].
  Eigen::Matrix<double, kNx + kNu, 1> stage_lagrangian_gradient(int k, const StateVec& x, const InputVec& u,
                                                                double sigma, const StateVec& lambda_k) const;

  PampcModel model_;
  PampcProblem problem_;
  Trajectory solution_;
  double solution_objective_ = 0.0;
};

// Solves the problem with Ipopt (MUMPS, print_level 0) to tolerance tol.
IpoptOutcome solve_with_ipopt(const PampcModel& model, const PampcProblem& problem, Hessian hessian, double tol);

}  // namespace swiftlet::control::pampc::reference
