// SPDX-License-Identifier: Apache-2.0
#include "pipelines/estimation/platform_ekf.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/LU>

#include "core/msg/time.hpp"

namespace swiftlet::estimation {

// Exact integration of constant v_t and omega over dt (an arc, or a line when omega -> 0), so
// predictions seconds ahead for the planner stay on the circle; Jacobian analytic.
PlatformEkf::State PlatformEkf::propagate(const State& x, double dt, Cov* F) {
  const double th = x(3), v = x(4), w = x(5);
  const double th1 = th + w * dt;
  const double s0 = std::sin(th), c0 = std::cos(th), s1 = std::sin(th1), c1 = std::cos(th1);
  State y = x;
  y(3) = th1;
  double dx_dw = 0.0, dy_dw = 0.0;
  double ex = 0.0, ey = 0.0;  // displacement per unit speed
  if (std::abs(w * dt) > 1e-6) {
    ex = (s1 - s0) / w;
    ey = (c0 - c1) / w;
    dx_dw = v * (c1 * dt / w - (s1 - s0) / (w * w));
    dy_dw = v * (s1 * dt / w - (c0 - c1) / (w * w));
  } else {
    // Second-order expansion around omega = 0.
    ex = c0 * dt - 0.5 * s0 * w * dt * dt;
    ey = s0 * dt + 0.5 * c0 * w * dt * dt;
    dx_dw = -0.5 * v * s0 * dt * dt;
    dy_dw = 0.5 * v * c0 * dt * dt;
  }
  y(0) += v * ex;
  y(1) += v * ey;
  if (F != nullptr) {
    F->setIdentity();
    (*F)(0, 3) = v * (std::abs(w * dt) > 1e-6 ? (c1 - c0) / w : -s0 * dt - 0.5 * c0 * w * dt * dt);
    (*F)(1, 3) = v * (std::abs(w * dt) > 1e-6 ? (s1 - s0) / w : c0 * dt - 0.5 * s0 * w * dt * dt);
    (*F)(0, 4) = ex;
    (*F)(1, 4) = ey;
    (*F)(0, 5) = dx_dw;
    (*F)(1, 5) = dy_dw;
    (*F)(3, 5) = dt;
  }
  return y;
}

PlatformEkf::PlatformEkf(const PlatformEkfParams& params) : params_(params) {
  models_ = params.maneuver_sigma_omega_rw > 0.0 ? 2 : 1;
  model_[0].sigma_omega_rw = params.sigma_omega_rw;
  model_[1].sigma_omega_rw = params.maneuver_sigma_omega_rw;
}

void PlatformEkf::predict_model(Model& m, double dt_s, const PlatformEkfParams& params) {
  double remaining = dt_s;
  while (remaining > 0.0) {
    const double dt = std::min(remaining, params.max_step_s);
    Cov F;
    m.x = propagate(m.x, dt, &F);
    // Continuous white noise on v_t' and omega' (and p_z), discretized to first order.
    Cov Q = Cov::Zero();
    Q(2, 2) = params.sigma_pz_rw * params.sigma_pz_rw * dt;
    Q(4, 4) = params.sigma_accel_mps2 * params.sigma_accel_mps2 * dt;
    Q(5, 5) = m.sigma_omega_rw * m.sigma_omega_rw * dt;
    m.P = F * m.P * F.transpose() + Q;
    remaining -= dt;
  }
}

// IMM interaction over an interval of dt_s: the two-state Markov chain's transition
// probabilities for that interval, each model restarted from the mixture of both weighted by
// the probability that it came from each; mu_ becomes the predicted model probabilities.
void PlatformEkf::mix(double dt_s) {
  if (models_ == 1) return;
  const double p_enter = 1.0 - std::exp(-params_.maneuver_rate_hz * dt_s);
  const double p_leave = 1.0 - std::exp(-dt_s / params_.maneuver_duration_s);
  const double pi[2][2] = {{1.0 - p_enter, p_enter}, {p_leave, 1.0 - p_leave}};
  Model mixed[2] = {model_[0], model_[1]};
  double c[2];
  for (int j = 0; j < 2; ++j) {
    c[j] = pi[0][j] * mu_[0] + pi[1][j] * mu_[1];
    const double w0 = pi[0][j] * mu_[0] / c[j], w1 = 1.0 - w0;
    mixed[j].x = w0 * model_[0].x + w1 * model_[1].x;
    const State d0 = model_[0].x - mixed[j].x, d1 = model_[1].x - mixed[j].x;
    mixed[j].P = w0 * (model_[0].P + d0 * d0.transpose()) + w1 * (model_[1].P + d1 * d1.transpose());
  }
  model_[0] = mixed[0];
  model_[1] = mixed[1];
  mu_[0] = c[0];
  mu_[1] = c[1];
}

void PlatformEkf::combine() {
  if (models_ == 1) {
    x_ = model_[0].x;
    P_ = model_[0].P;
    return;
  }
  x_ = mu_[0] * model_[0].x + mu_[1] * model_[1].x;
  const State d0 = model_[0].x - x_, d1 = model_[1].x - x_;
  P_ = mu_[0] * (model_[0].P + d0 * d0.transpose()) + mu_[1] * (model_[1].P + d1 * d1.transpose());
}

PlatformEkf::Update PlatformEkf::update(const Eigen::Vector3d& z_W, int64_t t_ns) {
  if (!initialized_) {
    const double since_first = ns_to_s(t_ns - first_t_ns_);
    if (!have_first_ || since_first > params_.max_init_gap_s || since_first < 0.0) {
      have_first_ = true;
      first_z_ = z_W;
      first_t_ns_ = t_ns;
      return Update::Initializing;
    }
    if (since_first < params_.init_baseline_s) return Update::Initializing;
    const Eigen::Vector3d d = z_W - first_z_;
    State x = State::Zero();
    x.head<3>() = z_W;
    const double speed = d.head<2>().norm() / since_first;
    x(3) = speed > 1e-3 ? std::atan2(d.y(), d.x()) : 0.0;
    x(4) = speed;
    Cov P = Cov::Zero();
    const double sz2 = params_.sigma_z_m * params_.sigma_z_m;
    P(0, 0) = P(1, 1) = P(2, 2) = sz2;
    P(3, 3) = params_.init_sigma_theta_rad * params_.init_sigma_theta_rad;
    P(4, 4) = params_.init_sigma_v_mps * params_.init_sigma_v_mps;
    P(5, 5) = params_.init_sigma_omega_radps * params_.init_sigma_omega_radps;
    for (Model& m : model_) {
      m.x = x;
      m.P = P;
    }
    // The chain's stationary split: rate x duration in the manoeuvre model per unit steady time.
    const double r = params_.maneuver_rate_hz * params_.maneuver_duration_s;
    mu_[0] = models_ == 2 ? 1.0 / (1.0 + r) : 1.0;
    mu_[1] = 1.0 - mu_[0];
    combine();
    t_ns_ = t_ns;
    initialized_ = true;
    have_first_ = false;
    rejected_run_ = 0;
    return Update::Initialized;
  }
  if (t_ns < t_ns_) return Update::Stale;
  const double dt_s = ns_to_s(t_ns - t_ns_);
  mix(dt_s);
  t_ns_ = t_ns;
  const double R = params_.sigma_z_m * params_.sigma_z_m;
  Eigen::Vector3d r[2];
  Eigen::Matrix3d S_inv[2];
  double nis[2], log_l[2];
  bool gated_in = false;
  for (int j = 0; j < models_; ++j) {
    predict_model(model_[j], dt_s, params_);
    r[j] = z_W - model_[j].x.head<3>();
    Eigen::Matrix3d S = model_[j].P.topLeftCorner<3, 3>();
    S.diagonal().array() += R;
    S_inv[j] = S.inverse();
    nis[j] = r[j].dot(S_inv[j] * r[j]);
    log_l[j] = -0.5 * (nis[j] + std::log(S.determinant()));
    gated_in = gated_in || nis[j] <= params_.gate_chi2;
  }
  if (!gated_in) {
    combine();
    ++rejected_;
    // A run of rejections means the filter, not the detector, is wrong (a confident state on the
    // wrong course rejects every true detection forever): start again from this detection.
    if (++rejected_run_ >= params_.reinit_after_rejections) {
      reset();
      ++reinits_;
      return update(z_W, t_ns);
    }
    return Update::Rejected;
  }
  rejected_run_ = 0;
  Eigen::Matrix<double, 3, kN> H = Eigen::Matrix<double, 3, kN>::Zero();
  H.leftCols<3>().setIdentity();
  for (int j = 0; j < models_; ++j) {
    Model& m = model_[j];
    const Eigen::Matrix<double, kN, 3> K = m.P.leftCols<3>() * S_inv[j];
    m.x += K * r[j];
    // Joseph form keeps P symmetric positive definite.
    const Cov I_KH = Cov::Identity() - K * H;
    m.P = I_KH * m.P * I_KH.transpose() + K * R * K.transpose();
  }
  if (models_ == 2) {
    // Model probabilities from the detection's likelihood under each (log domain: S is small).
    const double l_max = std::max(log_l[0], log_l[1]);
    const double w0 = mu_[0] * std::exp(log_l[0] - l_max), w1 = mu_[1] * std::exp(log_l[1] - l_max);
    mu_[0] = w0 / (w0 + w1);
    mu_[1] = 1.0 - mu_[0];
  }
  combine();
  return Update::Accepted;
}

PlatformPrediction PlatformEkf::predict(int64_t t_ns) const {
  const double dt = t_ns > t_ns_ ? ns_to_s(t_ns - t_ns_) : 0.0;
  const State y = propagate(x_, dt);
  PlatformPrediction out;
  out.p_W = y.head<3>();
  out.theta_rad = y(3);
  const double c = std::cos(y(3)), s = std::sin(y(3));
  out.v_W = Eigen::Vector3d(y(4) * c, y(4) * s, 0.0);
  out.a_W = Eigen::Vector3d(-y(4) * y(5) * s, y(4) * y(5) * c, 0.0);  // centripetal, v_t constant
  return out;
}

}  // namespace swiftlet::estimation
