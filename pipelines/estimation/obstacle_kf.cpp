// SPDX-License-Identifier: Apache-2.0
#include "pipelines/estimation/obstacle_kf.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/LU>

#include "core/msg/time.hpp"

namespace swiftlet::estimation {
namespace {

// Per axis: F = [1 dt; 0 1], Q = q [dt³/3 dt²/2; dt²/2 dt] (white acceleration of density q).
void axis_model(double dt, double q, Eigen::Matrix2d& F, Eigen::Matrix2d& Q) {
  F << 1.0, dt, 0.0, 1.0;
  Q << dt * dt * dt / 3.0, dt * dt / 2.0, dt * dt / 2.0, dt;
  Q *= q;
}

// The filtered (after-update) covariance at the Riccati recursion's fixed point for period dt.
Eigen::Matrix2d dare_axis(double dt, double q, double r) {
  Eigen::Matrix2d F, Q;
  axis_model(dt, q, F, Q);
  Eigen::Matrix2d P = Eigen::Matrix2d::Identity() * 1e3 * r;
  for (int it = 0; it < 100000; ++it) {
    const Eigen::Matrix2d Pp = F * P * F.transpose() + Q;
    const double s = Pp(0, 0) + r;
    const Eigen::Vector2d k = Pp.col(0) / s;
    Eigen::Matrix2d Pn = Pp - k * Pp.row(0);
    Pn = 0.5 * (Pn + Pn.transpose());
    const double change = (Pn - P).cwiseAbs().maxCoeff();
    P = Pn;
    if (change <= 1e-12 * P.cwiseAbs().maxCoeff()) break;
  }
  return P;
}

}  // namespace

ObstacleKf::ObstacleKf(const ObstacleKfParams& params) : params_(params) {
  const double q = params.sigma_accel_mps2 * params.sigma_accel_mps2;
  const double r = params.sigma_meas_m * params.sigma_meas_m;
  P0_axis_ = dare_axis(params.nominal_dt_s, q, r);
  const double v0 = params.init_sigma_v_mps * params.init_sigma_v_mps;
  if (v0 > P0_axis_(1, 1)) {
    // Keep the DARE correlation coefficient while widening the velocity.
    const double rho = P0_axis_(0, 1) / std::sqrt(P0_axis_(0, 0) * P0_axis_(1, 1));
    P0_axis_(1, 1) = v0;
    P0_axis_(0, 1) = P0_axis_(1, 0) = rho * std::sqrt(P0_axis_(0, 0) * v0);
  }
}

void ObstacleKf::init(const Eigen::Vector3d& p_W, int64_t t_ns) {
  x_.setZero();
  x_.head<3>() = p_W;
  P_.setZero();
  for (int a = 0; a < 3; ++a) {
    P_(a, a) = P0_axis_(0, 0);
    P_(a, a + 3) = P_(a + 3, a) = P0_axis_(0, 1);
    P_(a + 3, a + 3) = P0_axis_(1, 1);
  }
  t_ns_ = t_ns;
}

void ObstacleKf::predict(int64_t t_ns) {
  if (t_ns <= t_ns_) return;
  const double dt = ns_to_s(t_ns - t_ns_);
  Eigen::Matrix2d F, Q;
  axis_model(dt, params_.sigma_accel_mps2 * params_.sigma_accel_mps2, F, Q);
  x_.head<3>() += dt * x_.tail<3>();
  // The axes are decoupled: propagate each [p_a, v_a] block and the cross-axis blocks alike.
  Eigen::Matrix<double, 6, 6> Fm = Eigen::Matrix<double, 6, 6>::Identity();
  Fm.topRightCorner<3, 3>() = dt * Eigen::Matrix3d::Identity();
  P_ = Fm * P_ * Fm.transpose();
  for (int a = 0; a < 3; ++a) {
    P_(a, a) += Q(0, 0);
    P_(a, a + 3) += Q(0, 1);
    P_(a + 3, a) += Q(1, 0);
    P_(a + 3, a + 3) += Q(1, 1);
  }
  t_ns_ = t_ns;
}

void ObstacleKf::update(const Eigen::Vector3d& z_W, int64_t t_ns) {
  predict(t_ns);
  const double r = params_.sigma_meas_m * params_.sigma_meas_m;
  const Eigen::Matrix3d S = P_.topLeftCorner<3, 3>() + r * Eigen::Matrix3d::Identity();
  const Eigen::Matrix<double, 6, 3> K = P_.leftCols<3>() * S.inverse();
  x_ += K * (z_W - x_.head<3>());
  // Joseph form: keeps P symmetric positive definite over thousands of updates.
  Eigen::Matrix<double, 6, 6> IKH = Eigen::Matrix<double, 6, 6>::Identity();
  IKH.leftCols<3>() -= K;
  P_ = IKH * P_ * IKH.transpose() + r * K * K.transpose();
}

Eigen::Vector3d ObstacleKf::predicted_position(int64_t t_ns) const {
  const double dt = t_ns > t_ns_ ? ns_to_s(t_ns - t_ns_) : 0.0;
  return x_.head<3>() + dt * x_.tail<3>();
}

ObstacleTracker::ObstacleTracker(const ObstacleKfParams& params) : params_(params) {
  kf_.fill(ObstacleKf(params));
}

void ObstacleTracker::prune(int64_t t_ns) {
  const int64_t max_age = s_to_ns(params_.max_age_s);
  for (int i = 0; i < n_;) {
    if (t_ns - last_seen_[i] > max_age) {
      --n_;
      kf_[i] = kf_[n_];
      id_[i] = id_[n_];
      last_seen_[i] = last_seen_[n_];
      updates_[i] = updates_[n_];
    } else {
      ++i;
    }
  }
}

int ObstacleTracker::update(int64_t t_ns, std::span<const Eigen::Vector3d> centers_W, std::span<int> track_of) {
  prune(t_ns);
  for (int& k : track_of) k = -1;
  constexpr int kMaxDetections = 16;
  const int m = static_cast<int>(std::min<size_t>(centers_W.size(), kMaxDetections));
  dropped_ += centers_W.size() - static_cast<size_t>(m);
  std::array<Eigen::Vector3d, kMaxTracks> predicted;
  for (int i = 0; i < n_; ++i) predicted[i] = kf_[i].predicted_position(t_ns);
  std::array<bool, kMaxTracks> track_used{};
  std::array<bool, kMaxDetections> det_used{};
  const double gate2 = params_.gate_radius_m * params_.gate_radius_m;
  // Nearest pair first within the gate.
  for (;;) {
    double best = std::numeric_limits<double>::infinity();
    int bi = -1, bj = -1;
    for (int i = 0; i < n_; ++i) {
      if (track_used[i]) continue;
      for (int j = 0; j < m; ++j) {
        if (det_used[j]) continue;
        const double d2 = (predicted[i] - centers_W[j]).squaredNorm();
        if (d2 <= gate2 && d2 < best) {
          best = d2;
          bi = i;
          bj = j;
        }
      }
    }
    if (bi < 0) break;
    track_used[bi] = det_used[bj] = true;
    if (static_cast<size_t>(bj) < track_of.size()) track_of[bj] = bi;
    kf_[bi].update(centers_W[bj], t_ns);
    last_seen_[bi] = t_ns;
    ++updates_[bi];
  }
  int started = 0;
  for (int j = 0; j < m; ++j) {
    if (det_used[j]) continue;
    if (n_ == kMaxTracks) {
      ++dropped_;
      continue;
    }
    if (static_cast<size_t>(j) < track_of.size()) track_of[j] = n_;
    kf_[n_].init(centers_W[j], t_ns);
    id_[n_] = next_id_++;
    last_seen_[n_] = t_ns;
    updates_[n_] = 1;
    ++n_;
    ++started;
  }
  return started;
}

ObstacleTrack ObstacleTracker::track(int i) const {
  ObstacleTrack t;
  t.id = id_[i];
  t.p_W = kf_[i].p_W();
  t.v_W = kf_[i].v_W();
  t.t_ns = kf_[i].time_ns();
  t.last_seen_ns = last_seen_[i];
  t.updates = updates_[i];
  return t;
}

}  // namespace swiftlet::estimation
