// SPDX-License-Identifier: Apache-2.0
#include "pipelines/control/pampc/pampc_rti.hpp"

#include <algorithm>
#include <cmath>

namespace swiftlet::control::pampc {

namespace {

// a - b for states whose quaternion is a plain 4-vector: a's quaternion is taken with the sign
// nearest b's (q and -q are the same attitude).
StateVec state_difference(const StateVec& a, const StateVec& b) {
  StateVec d = a - b;
  if (a.segment<4>(3).dot(b.segment<4>(3)) < 0.0) d.segment<4>(3) = -a.segment<4>(3) - b.segment<4>(3);
  return d;
}

}  // namespace

bool PampcRti::init(const PampcRtiParams& params) {
  if (params.model.horizon_n != kHorizon) return false;
  model_ = PampcModel(params.model);
  solver_.set_params(params.qp);
  perception_weight_ = params.perception_weight;
  reset(StateVec::Zero());
  return true;
}

void PampcRti::reset(const StateVec& x) {
  have_warm_ = false;
  prepared_ = false;
  InputVec hover = InputVec::Zero();
  hover(0) = model_.params().gravity_mps2;
  for (auto& xk : x_) xk = x;
  for (auto& uk : u_) uk = hover;
  for (auto& r : refs_) {
    r.x_ref = x;
    r.u_ref = hover;
  }
}

void PampcRti::set_point_of_interest(const Eigen::Vector3d& p_f_W) {
  if (p_f_W == model_.params().p_f_W) return;
  PampcModelParams p = model_.params();
  p.p_f_W = p_f_W;
  model_ = PampcModel(p);
}

StateVec PampcRti::predict(const StateVec& x, const InputVec& u, double h) const { return model_.rk4(x, u, h); }

bool PampcRti::prepare(const StateVec& x0_pred) {
  prepared_ = false;
  StageWeights w = model_.stage_weights();
  w.q_p *= perception_active_ ? perception_weight_ : 0.0;
  for (int k = 0; k < kHorizon; ++k) {
    const auto i = static_cast<size_t>(k);
    model_.linearize_stage(x_[i], u_[i], x_[i + 1], refs_[i], w, stage_);
    qp_.A[i] = stage_.A;
    qp_.B[i] = stage_.B;
    qp_.b[i] = stage_.b;
    if (k > 0) {
      qp_.Q[i] = stage_.Q;
      qp_.q[i] = stage_.q;
    }
    qp_.S[i] = stage_.S;
    qp_.R[i] = stage_.R;
    qp_.r[i] = stage_.r;
    model_.input_bounds(u_[i], qp_.u_lo[i], qp_.u_hi[i]);
  }
  // B.13 on every state but the fixed x_0, the terminal one included.
  for (size_t i = 1; i <= kHorizon; ++i) {
    Eigen::Vector3d lo, hi;
    model_.velocity_bounds(x_[i], lo, hi);
    qp_.x_lo[i].setConstant(-Qp::kInf);
    qp_.x_hi[i].setConstant(Qp::kInf);
    qp_.x_lo[i].segment<3>(7) = lo;
    qp_.x_hi[i].segment<3>(7) = hi;
  }
  model_.linearize_terminal(x_[kHorizon], refs_[kHorizon].x_ref, model_.terminal_weights().q_x, qp_.Q[kHorizon],
                            qp_.q[kHorizon]);
  qp_.x0 = state_difference(x0_pred, x_[0]);
  // Ticks are 10 ms apart on a 100 ms grid, so the active set and multipliers barely move between
  // QPs: warm-start from the last ones (steps zero, the guess already holds the last update).
  qp_info_ = have_warm_ ? solver_.solve(qp_, warm_) : solver_.solve(qp_);
  if (!qp_info_.solved()) {
    have_warm_ = false;
    return false;
  }
  const auto& sol = solver_.solution();
  bool finite = true;
  for (size_t i = 0; i <= kHorizon; ++i) {
    finite = finite && sol.x[i].allFinite() && (i == kHorizon || sol.u[i].allFinite());
  }
  if (!finite) {
    have_warm_ = false;
    return false;
  }
  warm_ = sol;
  for (auto& dx : warm_.x) dx.setZero();
  for (auto& du : warm_.u) du.setZero();
  have_warm_ = true;
  // The quaternion is not renormalized: the QP's step keeps the shooting nodes consistent with
  // RK4, and x_0 comes from the (unit) estimate every tick, so its norm cannot drift.
  for (size_t i = 0; i <= kHorizon; ++i) {
    x_[i] += sol.x[i];
    if (i < kHorizon) u_[i] += sol.u[i];
  }
  prepared_ = true;
  return true;
}

PampcRti::Result PampcRti::feedback(const StateVec& x_hat) {
  Result res;
  if (!prepared_) return res;
  prepared_ = false;
  const StateVec d = state_difference(x_hat, x_[0]);  // x_[0] is x0_pred after prepare()
  if (!solver_.sensitivity(qp_, d, du_, dx_)) return res;
  bool finite = true;
  for (size_t i = 0; i <= kHorizon; ++i) finite = finite && dx_[i].allFinite() && (i == kHorizon || du_[i].allFinite());
  if (!finite) return res;
  for (size_t i = 0; i <= kHorizon; ++i) {
    x_[i] += dx_[i];
    if (i < kHorizon) u_[i] += du_[i];
  }
  // Bounds the predictor may cross where the active set would change.
  const PampcModelParams& p = model_.params();
  res.u0 = u_[0];
  res.u0(0) = std::clamp(res.u0(0), p.c_min_mps2, p.c_max_mps2);
  for (int j = 0; j < 3; ++j) res.u0(1 + j) = std::clamp(res.u0(1 + j), -p.omega_max_radps(j), p.omega_max_radps(j));
  res.ok = true;
  return res;
}

}  // namespace swiftlet::control::pampc
