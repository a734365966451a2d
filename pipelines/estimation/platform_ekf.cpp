// SPDX-License-Identifier: Apache-2.0
#include "pipelines/estimation/platform_ekf.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/LU>

namespace swiftlet::estimation {

namespace {
constexpr double kNsToS = 1e-9;
}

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

void PlatformEkf::predict_to(int64_t t_ns) {
  double remaining = static_cast<double>(t_ns - t_ns_) * kNsToS;
  while (remaining > 0.0) {
    const double dt = std::min(remaining, params_.max_step_s);
    Cov F;
    x_ = propagate(x_, dt, &F);
    // Continuous white noise on v_t' and omega' (and p_z), discretized to first order.
    Cov Q = Cov::Zero();
    Q(2, 2) = params_.sigma_pz_rw * params_.sigma_pz_rw * dt;
    Q(4, 4) = params_.sigma_accel_mps2 * params_.sigma_accel_mps2 * dt;
    Q(5, 5) = params_.sigma_omega_rw * params_.sigma_omega_rw * dt;
    P_ = F * P_ * F.transpose() + Q;
    remaining -= dt;
  }
  t_ns_ = t_ns;
}

PlatformEkf::Update PlatformEkf::update(const Eigen::Vector3d& z_W, int64_t t_ns) {
  if (!initialized_) {
    const double since_first = static_cast<double>(t_ns - first_t_ns_) * kNsToS;
    if (!have_first_ || since_first > params_.max_init_gap_s || since_first < 0.0) {
      have_first_ = true;
      first_z_ = z_W;
      first_t_ns_ = t_ns;
      return Update::Initializing;
    }
    if (since_first < params_.init_baseline_s) return Update::Initializing;
    const Eigen::Vector3d d = z_W - first_z_;
    x_.setZero();
    x_.head<3>() = z_W;
    const double speed = d.head<2>().norm() / since_first;
    x_(3) = speed > 1e-3 ? std::atan2(d.y(), d.x()) : 0.0;
    x_(4) = speed;
    P_.setZero();
    const double sz2 = params_.sigma_z_m * params_.sigma_z_m;
    P_(0, 0) = P_(1, 1) = P_(2, 2) = sz2;
    P_(3, 3) = params_.init_sigma_theta_rad * params_.init_sigma_theta_rad;
    P_(4, 4) = params_.init_sigma_v_mps * params_.init_sigma_v_mps;
    P_(5, 5) = params_.init_sigma_omega_radps * params_.init_sigma_omega_radps;
    t_ns_ = t_ns;
    initialized_ = true;
    have_first_ = false;
    rejected_run_ = 0;
    return Update::Initialized;
  }
  if (t_ns < t_ns_) return Update::Stale;
  predict_to(t_ns);
  Eigen::Matrix<double, 3, kN> H = Eigen::Matrix<double, 3, kN>::Zero();
  H.leftCols<3>().setIdentity();
  const Eigen::Vector3d r = z_W - x_.head<3>();
  Eigen::Matrix3d S = P_.topLeftCorner<3, 3>();
  S.diagonal().array() += params_.sigma_z_m * params_.sigma_z_m;
  const Eigen::Matrix3d S_inv = S.inverse();
  if (r.dot(S_inv * r) > params_.gate_chi2) {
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
  const Eigen::Matrix<double, kN, 3> K = P_.leftCols<3>() * S_inv;
  x_ += K * r;
  // Joseph form keeps P symmetric positive definite.
  const Cov I_KH = Cov::Identity() - K * H;
  P_ = I_KH * P_ * I_KH.transpose() + K * (params_.sigma_z_m * params_.sigma_z_m) * K.transpose();
  return Update::Accepted;
}

PlatformPrediction PlatformEkf::predict(int64_t t_ns) const {
  const double dt = t_ns > t_ns_ ? static_cast<double>(t_ns - t_ns_) * kNsToS : 0.0;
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
