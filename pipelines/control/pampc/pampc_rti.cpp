// SPDX-License-Identifier: Apache-2.0
#include "pipelines/control/pampc/pampc_rti.hpp"

#include <cmath>

namespace swiftlet::control::pampc {

bool PampcRti::init(const PampcRtiParams& params) {
  if (params.model.horizon_n != kHorizon) return false;
  model_ = PampcModel(params.model);
  solver_.set_params(params.qp);
  reset(StateVec::Zero());
  return true;
}

void PampcRti::reset(const StateVec& x) {
  have_warm_ = false;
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
  PampcModelParams p = model_.params();
  p.p_f_W = p_f_W;
  model_ = PampcModel(p);
}

void PampcRti::prepare() {
  StageWeights w = model_.stage_weights();
  w.q_p *= perception_scale_;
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
    if (k > 0) {
      Eigen::Vector3d lo, hi;
      model_.velocity_bounds(x_[i], lo, hi);
      qp_.x_lo[i].setConstant(Qp::kInf * -1.0);
      qp_.x_hi[i].setConstant(Qp::kInf);
      qp_.x_lo[i].segment<3>(7) = lo;
      qp_.x_hi[i].segment<3>(7) = hi;
    }
  }
  model_.linearize_terminal(x_[kHorizon], refs_[kHorizon].x_ref, model_.terminal_weights().q_x, qp_.Q[kHorizon],
                            qp_.q[kHorizon]);
}

PampcRti::Result PampcRti::feedback(const StateVec& x_hat) {
  Result res;
  qp_.x0 = x_hat - x_[0];
  // The state's quaternion is a plain 4-vector: use the sign of the estimate nearest the guess.
  if (x_hat.segment<4>(3).dot(x_[0].segment<4>(3)) < 0.0) qp_.x0.segment<4>(3) = -x_hat.segment<4>(3) - x_[0].segment<4>(3);
  // Ticks are 10 ms apart on a 100 ms grid, so the active set and multipliers barely move between
  // QPs: warm-start from the last ones (steps zero, the guess already holds the last update).
  res.qp = have_warm_ ? solver_.solve(qp_, warm_) : solver_.solve(qp_);
  if (!res.qp.solved()) {
    have_warm_ = false;
    return res;
  }
  const auto& sol = solver_.solution();
  warm_ = sol;
  for (auto& dx : warm_.x) dx.setZero();
  for (auto& du : warm_.u) du.setZero();
  have_warm_ = true;
  bool finite = true;
  for (int k = 0; k <= kHorizon; ++k) {
    const auto i = static_cast<size_t>(k);
    x_[i] += sol.x[i];
    x_[i].segment<4>(3).normalize();
    if (k < kHorizon) u_[i] += sol.u[i];
    finite = finite && x_[i].allFinite() && (k == kHorizon || u_[i].allFinite());
  }
  res.u0 = u_[0];
  res.ok = finite;
  return res;
}

}  // namespace swiftlet::control::pampc
