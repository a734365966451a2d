// SPDX-License-Identifier: Apache-2.0
// The perception-aware MPC's solver loop (App. B.4): multiple shooting over N = 20 stages of
// dt = 0.1 s (B.6.4), Gauss–Newton Hessian, one SQP real-time iteration per control tick (B.5.1:
// "one iteration at each control loop ... keep the previous solution as initialization").
//
// The iteration is split so that the work after a new estimate is one sweep (advanced-step RTI):
//   prepare(x0_pred)  after the last command went out: linearize every stage around the guess
//                     and solve the QP for the state predicted at the next tick;
//   feedback(x_hat)   when the estimate arrives: move the prepared solution to x_hat with the
//                     QP's tangential predictor (RiccatiIpm::sensitivity, active set frozen) —
//                     exactly the QP solution at x_hat unless the active set changes.
// Repeating prepare(x0); feedback(x0) from a fixed x0 is plain Gauss–Newton SQP and converges to
// the NLP's KKT point (tests/reference compares it with Ipopt). Since 10 ms ≪ dt the previous
// solution is the next guess on the same grid (no shift). Input boxes (B.11–B.12) and velocity
// boxes (B.13) go to the QP; depth positivity (B.6.2) is kept by switching the perception cost
// off where the point is at or behind the camera (pampc_model.hpp): the QP takes boxes only.
#pragma once
#include <array>
#include <string>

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
  // Scale on the perception weights Q_p; 0 gives the perception-unaware baseline (B.5.2).
  double perception_weight = 1.0;
  template <class R> void valid(R& report) const {
    if (model.horizon_n != kHorizon) {
      report("model.horizon_n", "must be " + std::to_string(kHorizon) + " (the horizon the solver is compiled for)");
    }
  }
  template <class V> void visit(V& v) {
    v.num("perception_weight", perception_weight, 0.0, 1e3, "scale on the perception weights q_p (0: baseline)");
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
    bool ok = false;                 // a prepared solution existed and the correction is finite
  };

  // False if the params do not fit the compiled horizon (horizon_n must be kHorizon).
  bool init(const PampcRtiParams& params);
  // Initial guess: hover at x (all stages), e.g. when arming.
  void reset(const StateVec& x);
  // References of stages 0..N (index N: terminal state only).
  void set_reference(int k, const StageReference& ref) { refs_[static_cast<size_t>(k)] = ref; }
  void set_point_of_interest(const Eigen::Vector3d& p_f_W);
  // Without a point of interest the perception cost is off; with one it has perception_weight.
  void set_perception_active(bool active) { perception_active_ = active; }

  // Preparation phase: linearize around the guess, solve the QP from x0_pred (the state expected
  // at the next feedback) and take its step. False if the QP failed or the result is not finite;
  // the guess is then unchanged and feedback() fails until the next successful prepare().
  bool prepare(const StateVec& x0_pred);
  // Feedback phase: the prepared solution corrected to the estimate x_hat; u0 clamped to B.11–B.12.
  Result feedback(const StateVec& x_hat);
  // x after h seconds of constant input u (RK4 of the model), e.g. the estimate one tick ahead.
  StateVec predict(const StateVec& x, const InputVec& u, double h) const;
  const QpInfo& last_qp() const { return qp_info_; }

  const std::array<StateVec, kHorizon + 1>& states() const { return x_; }
  const std::array<InputVec, kHorizon>& inputs() const { return u_; }
  const PampcModel& model() const { return model_; }

 private:
  PampcModel model_{PampcModelParams{}};
  Solver solver_;
  Qp qp_;
  Solver::Solution warm_;  // last QP's multipliers with zero steps: the next QP's warm start
  bool have_warm_ = false;
  bool prepared_ = false;
  QpInfo qp_info_;
  std::array<StateVec, kHorizon + 1> dx_{};
  std::array<InputVec, kHorizon> du_{};
  std::array<StateVec, kHorizon + 1> x_{};
  std::array<InputVec, kHorizon> u_{};
  std::array<StageReference, kHorizon + 1> refs_{};
  StageQp stage_;
  double perception_weight_ = 1.0;
  bool perception_active_ = true;
};

}  // namespace swiftlet::control::pampc
