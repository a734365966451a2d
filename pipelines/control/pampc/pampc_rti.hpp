// SPDX-License-Identifier: Apache-2.0
// The perception-aware MPC's solver loop (App. B.4): multiple shooting over N = 20 stages of
// dt = 0.1 s (B.6.4), Gauss–Newton Hessian, one SQP real-time iteration per control tick, split
// into a preparation phase (linearize every stage around the current guess, before the new
// estimate arrives) and a short feedback phase (x0 from the estimate, one structured QP solve,
// update). Runs at 100 Hz; since 10 ms ≪ dt the previous solution is reused as the next guess on
// the same grid (no shift). Input boxes (B.11–B.12) and velocity boxes (B.13) go to the QP;
// the depth-positivity constraint (B.6.2) needs general linear rows the QP does not take yet —
// the perception cost is switched off behind the camera instead (pampc_model.hpp).
#pragma once
#include <array>

#include "pipelines/control/pampc/pampc_model.hpp"
#include "pipelines/control/pampc/riccati_ipm.hpp"

namespace swiftlet::control::pampc {

inline constexpr int kHorizon = 20;

struct PampcRtiParams {
  PampcModelParams model;
  // One RTI only needs the QP to the accuracy of its linearization: looser than the solver's
  // stand-alone defaults, which saves interior-point iterations every tick.
  RiccatiIpmParams qp = [] {
    RiccatiIpmParams p;
    p.tol_stationarity = 1e-6;
    p.tol_feasibility = 1e-7;
    p.tol_complementarity = 1e-7;
    return p;
  }();
  template <class V> void visit(V& v) {
    v.section("model", model);
    v.section("qp", qp);
  }
};

class PampcRti {
 public:
  using Qp = OcpQp<kNx, kNu, kHorizon>;
  using Solver = RiccatiIpm<kNx, kNu, kHorizon>;

  struct Result {
    InputVec u0 = InputVec::Zero();  // [c, omega_B] to apply now
    QpInfo qp;
    bool ok = false;                 // QP solved and the result is finite
  };

  // False if the params do not fit the compiled horizon (horizon_n must be kHorizon).
  bool init(const PampcRtiParams& params);
  // Initial guess: hover at x (all stages), e.g. when arming.
  void reset(const StateVec& x);
  // References of stages 0..N (index N: terminal state only).
  void set_reference(int k, const StageReference& ref) { refs_[static_cast<size_t>(k)] = ref; }
  void set_point_of_interest(const Eigen::Vector3d& p_f_W);
  void set_perception_weight(double scale) { perception_scale_ = scale; }

  // Preparation phase: linearize all stages around the current guess.
  void prepare();
  // Feedback phase: one QP solve from the estimate x_hat and the guess update.
  Result feedback(const StateVec& x_hat);

  const std::array<StateVec, kHorizon + 1>& states() const { return x_; }
  const std::array<InputVec, kHorizon>& inputs() const { return u_; }
  const PampcModel& model() const { return model_; }

 private:
  PampcModel model_{PampcModelParams{}};
  Solver solver_;
  Qp qp_;
  Solver::Solution warm_;  // last QP's multipliers with zero steps: the next QP's warm start
  bool have_warm_ = false;
  std::array<StateVec, kHorizon + 1> x_{};
  std::array<InputVec, kHorizon> u_{};
  std::array<StageReference, kHorizon + 1> refs_{};
  StageQp stage_;
  double perception_scale_ = 1.0;
};

}  // namespace swiftlet::control::pampc
