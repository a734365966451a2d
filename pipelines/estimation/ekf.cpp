// SPDX-License-Identifier: Apache-2.0
// Error-state EKF of ekf.hpp. Error state dx = [dp dv dtheta db_a db_g] with the attitude error
// local (body frame): q_true = q ⊗ Exp(dtheta) (Sola 2017, §5.3.3, "global-to-local" right
// perturbation). Process noise is given as continuous densities and discretized per interval:
// the variance of integrated white noise over dt is sigma² dt (Sola §5.4.3 with
// sigma_discrete² = sigma_c² / dt).
#include "pipelines/estimation/ekf.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Cholesky>

#include "core/msg/gravity.hpp"
#include "core/msg/time.hpp"
#include "pipelines/estimation/so3.hpp"

namespace swiftlet::estimation {
namespace {

constexpr int kP = 0;
constexpr int kV = 3;
constexpr int kTh = 6;
constexpr int kBa = 9;
constexpr int kBg = 12;

bool finite(const msg::PoseMeasurement& z) {
  return z.p_WB.allFinite() && z.q_WB.coeffs().allFinite() && std::isfinite(z.sigma_p_m) &&
         std::isfinite(z.sigma_q_rad) && z.sigma_p_m > 0.0 &&
         (!z.has_attitude || z.sigma_q_rad > 0.0) && z.q_WB.norm() > 0.5;
}

}  // namespace

void Ekf::init(const EkfParams& params) {
  params_ = params;
  capacity_ = std::max(2, params.buffer_len);
  buffer_.assign(static_cast<size_t>(capacity_), Entry{});
  head_ = 0;
  size_ = 0;
  initialized_ = false;
  last_update_stamp_ns_ = 0;
  counters_ = Counters{};
}

Ekf::Cov Ekf::initial_covariance() const {
  Eigen::Matrix<double, 15, 1> d;
  d.segment<3>(kP).setConstant(params_.init_sigma_p_m * params_.init_sigma_p_m);
  d.segment<3>(kV).setConstant(params_.init_sigma_v_mps * params_.init_sigma_v_mps);
  d.segment<3>(kTh).setConstant(params_.init_sigma_theta_rad * params_.init_sigma_theta_rad);
  d.segment<3>(kBa).setConstant(params_.init_sigma_ba * params_.init_sigma_ba);
  d.segment<3>(kBg).setConstant(params_.init_sigma_bg * params_.init_sigma_bg);
  return d.asDiagonal();
}

void Ekf::reset(const msg::StateEstimate& x0, int64_t stamp_ns) {
  head_ = 0;
  size_ = 0;
  Entry& e = push_back();
  e.stamp_ns = stamp_ns;
  e.x.p_WB = x0.p_WB;
  e.x.v_WB = x0.v_WB;
  e.x.q_WB = x0.q_WB.normalized();
  e.x.b_a = x0.b_a;
  e.x.b_g = x0.b_g;
  e.P = initial_covariance();
  e.has_imu = false;
  initialized_ = true;
  last_update_stamp_ns_ = stamp_ns;
}

Ekf::Entry& Ekf::push_back() {
  if (size_ < capacity_) {
    ++size_;
  } else {
    head_ = (head_ + 1) % capacity_;  // overwrite the oldest
  }
  return buffer_[slot(size_ - 1)];
}

int Ekf::find_at_or_before(int64_t stamp_ns) const {
  int lo = 0;
  int hi = size_;  // first index with stamp > stamp_ns lies in [lo, hi]
  while (lo < hi) {
    const int mid = (lo + hi) / 2;
    if (buffer_[slot(mid)].stamp_ns <= stamp_ns) {
      lo = mid + 1;
    } else {
      hi = mid;
    }
  }
  return lo - 1;
}

void Ekf::propagate(const msg::ImuSample& imu) {
  if (buffer_.empty()) return;  // init() not called
  const int64_t stamp_ns = imu.header.stamp_ns;
  const int prev_slot = newest_slot();
  if (size_ > 0 && stamp_ns <= buffer_[prev_slot].stamp_ns) return;
  const bool integrate = initialized_ && size_ > 0;
  Entry& cur = push_back();  // capacity_ >= 2, so prev_slot is not overwritten
  cur.stamp_ns = stamp_ns;
  cur.f_B = imu.f_B;
  cur.omega_B = imu.omega_B;
  cur.has_imu = true;
  if (integrate) step(buffer_[prev_slot], cur);
  ++counters_.propagated;
}

// Nominal kinematics (Sola §5.4.1) integrated with the trapezoid rule between the samples at
// the two ends of the interval; error-state transition F (§5.4.3) to first order in dt.
void Ekf::step(const Entry& prev, Entry& cur) const {
  const double dt = ns_to_s(cur.stamp_ns - prev.stamp_ns);
  if (dt > kMaxImuDt_s) {
    cur.x = prev.x;
    cur.P = prev.P;
    return;
  }
  const Nominal& x = prev.x;
  const Eigen::Vector3d& f0 = prev.has_imu ? prev.f_B : cur.f_B;
  const Eigen::Vector3d& w0 = prev.has_imu ? prev.omega_B : cur.omega_B;
  const Eigen::Vector3d omega_B = 0.5 * (w0 + cur.omega_B) - x.b_g;
  const Eigen::Quaterniond dq = exp_quat(omega_B * dt);
  const Eigen::Matrix3d R0 = x.q_WB.toRotationMatrix();
  Nominal& y = cur.x;
  y.q_WB = (x.q_WB * dq).normalized();
  const Eigen::Matrix3d R1 = y.q_WB.toRotationMatrix();
  const Eigen::Vector3d a0_W = R0 * (f0 - x.b_a) + gravity_W();
  const Eigen::Vector3d a1_W = R1 * (cur.f_B - x.b_a) + gravity_W();
  const Eigen::Vector3d a_W = 0.5 * (a0_W + a1_W);
  y.p_WB = x.p_WB + x.v_WB * dt + 0.5 * dt * dt * a_W;
  y.v_WB = x.v_WB + a_W * dt;
  y.b_a = x.b_a;
  y.b_g = x.b_g;

  // F = I + blocks; only the blocks below differ from identity.
  const Eigen::Vector3d f_mid_B = 0.5 * (f0 + cur.f_B) - x.b_a;
  Cov F = Cov::Identity();
  F.block<3, 3>(kP, kV).diagonal().setConstant(dt);
  F.block<3, 3>(kV, kTh) = -R0 * skew(f_mid_B) * dt;
  F.block<3, 3>(kV, kBa) = -R0 * dt;
  F.block<3, 3>(kTh, kTh) = dq.toRotationMatrix().transpose();
  F.block<3, 3>(kTh, kBg).diagonal().setConstant(-dt);

  // Propagate P = F P F^T + Q. F is identity except in rows dv/dtheta and column dv of dp,
  // so only those rows change in F P, and only the matching columns in (F P) F^T.
  Cov FP = prev.P;
  FP.middleRows<3>(kP) += dt * prev.P.middleRows<3>(kV);
  FP.middleRows<3>(kV) += F.block<3, 6>(kV, kTh) * prev.P.middleRows<6>(kTh);
  FP.middleRows<3>(kTh) = F.block<3, 3>(kTh, kTh) * prev.P.middleRows<3>(kTh) -
                          dt * prev.P.middleRows<3>(kBg);
  Cov& P = cur.P;
  P = FP;
  P.middleCols<3>(kP) += dt * FP.middleCols<3>(kV);
  P.middleCols<3>(kV) += FP.middleCols<6>(kTh) * F.block<3, 6>(kV, kTh).transpose();
  P.middleCols<3>(kTh) = FP.middleCols<3>(kTh) * F.block<3, 3>(kTh, kTh).transpose() -
                         dt * FP.middleCols<3>(kBg);
  P.diagonal().segment<3>(kV).array() += params_.sigma_acc_noise * params_.sigma_acc_noise * dt;
  P.diagonal().segment<3>(kTh).array() +=
      params_.sigma_gyro_noise * params_.sigma_gyro_noise * dt;
  P.diagonal().segment<3>(kBa).array() +=
      params_.sigma_acc_bias_rw * params_.sigma_acc_bias_rw * dt;
  P.diagonal().segment<3>(kBg).array() +=
      params_.sigma_gyro_bias_rw * params_.sigma_gyro_bias_rw * dt;
}

void Ekf::repropagate_from(int i) {
  for (int k = i + 1; k < size_; ++k) step(buffer_[slot(k - 1)], buffer_[slot(k)]);
}

// First pose: p and q from the measurement (level, yaw 0 without attitude), v and biases 0.
void Ekf::initialize_entry(Entry& e, const msg::PoseMeasurement& z) const {
  e.x = Nominal{};
  e.x.p_WB = z.p_WB;
  if (z.has_attitude) e.x.q_WB = z.q_WB.normalized();
  e.P = initial_covariance();
}

UpdateStatus Ekf::update_pose(const msg::PoseMeasurement& z) {
  if (buffer_.empty()) return UpdateStatus::NotInitialized;  // init() not called
  const int64_t t_ns = z.header.stamp_ns;
  if (!finite(z)) {
    ++counters_.gated;
    return UpdateStatus::Gated;
  }
  if (size_ == 0) {
    // A pose before any IMU sample: start the buffer with it.
    Entry& e = push_back();
    e.stamp_ns = t_ns;
    e.has_imu = false;
    initialize_entry(e, z);
    initialized_ = true;
    last_update_stamp_ns_ = t_ns;
    return UpdateStatus::Initialized;
  }
  const int64_t newest_ns = buffer_[newest_slot()].stamp_ns;
  if (t_ns > newest_ns) {
    ++counters_.future;
    return UpdateStatus::FromFuture;
  }
  const auto max_delay_ns = s_to_ns(params_.max_delay_s);
  const int i = find_at_or_before(t_ns);
  // Re-propagation does not replay updates, so a rollback behind the last applied update
  // would silently drop it: such out-of-order measurements count as too old.
  if (i < 0 || newest_ns - t_ns > max_delay_ns ||
      (initialized_ && buffer_[slot(i)].stamp_ns < last_update_stamp_ns_)) {
    ++counters_.too_old;
    return UpdateStatus::TooOld;
  }
  Entry& e = buffer_[slot(i)];
  UpdateStatus status = UpdateStatus::Applied;
  if (!initialized_) {
    initialize_entry(e, z);
    initialized_ = true;
    status = UpdateStatus::Initialized;
  } else if (correct(e, z)) {
    ++counters_.applied;
  } else {
    ++counters_.gated;
    return UpdateStatus::Gated;
  }
  last_update_stamp_ns_ = e.stamp_ns;
  repropagate_from(i);
  return status;
}

bool Ekf::correct(Entry& e, const msg::PoseMeasurement& z) const {
  const Eigen::Vector3d r_p = z.p_WB - e.x.p_WB;
  const double var_p = z.sigma_p_m * z.sigma_p_m;
  if (!z.has_attitude) {
    Eigen::Matrix<double, 3, 15> H = Eigen::Matrix<double, 3, 15>::Zero();
    H.block<3, 3>(0, kP).setIdentity();
    const Eigen::Matrix3d R = Eigen::Matrix3d::Identity() * var_p;
    return correct_with<3>(e, H, r_p, R);
  }
  // Attitude residual in the local error frame: q_z = q ⊗ Exp(dtheta) ⇒ dtheta = Log(q⁻¹ ⊗ q_z),
  // with H_theta = I to first order (Sola §6.1.1).
  Eigen::Matrix<double, 6, 1> r;
  r.head<3>() = r_p;
  r.tail<3>() = log_quat(e.x.q_WB.conjugate() * z.q_WB.normalized());
  Eigen::Matrix<double, 6, 15> H = Eigen::Matrix<double, 6, 15>::Zero();
  H.block<3, 3>(0, kP).setIdentity();
  H.block<3, 3>(3, kTh).setIdentity();
  Eigen::Matrix<double, 6, 1> var;
  var.head<3>().setConstant(var_p);
  var.tail<3>().setConstant(z.sigma_q_rad * z.sigma_q_rad);
  const Eigen::Matrix<double, 6, 6> R = var.asDiagonal();
  return correct_with<6>(e, H, r, R);
}

// Gate, Kalman gain, Joseph-form covariance update (Sola §6.1), injection of the error into
// the nominal state (§6.2) and the reset Jacobian G = diag(I, I, I - [dtheta/2]x, I, I)
// (§6.3), P <- G P G^T.
template <int M>
bool Ekf::correct_with(Entry& e, const Eigen::Matrix<double, M, 15>& H,
                       const Eigen::Matrix<double, M, 1>& r,
                       const Eigen::Matrix<double, M, M>& R) const {
  Cov& P = e.P;
  const Eigen::Matrix<double, M, 15> HP = H * P;
  const Eigen::Matrix<double, M, M> S = HP * H.transpose() + R;
  const Eigen::LLT<Eigen::Matrix<double, M, M>> llt(S);
  if (llt.info() != Eigen::Success) return false;
  const double d2 = r.dot(llt.solve(r));
  if (!(d2 <= params_.gate_chi2)) return false;
  const Eigen::Matrix<double, 15, M> K = llt.solve(HP).transpose();  // P H^T S⁻¹, P symmetric
  const Eigen::Matrix<double, 15, 1> dx = K * r;

  const Cov IKH = Cov::Identity() - K * H;
  const Cov P_new = IKH * P * IKH.transpose() + K * R * K.transpose();

  Nominal& x = e.x;
  x.p_WB += dx.segment<3>(kP);
  x.v_WB += dx.segment<3>(kV);
  x.q_WB = (x.q_WB * exp_quat(dx.segment<3>(kTh))).normalized();
  x.b_a += dx.segment<3>(kBa);
  x.b_g += dx.segment<3>(kBg);

  // G touches only the dtheta rows and columns.
  const Eigen::Matrix3d G_th = Eigen::Matrix3d::Identity() - skew(0.5 * dx.segment<3>(kTh));
  P = P_new;
  P.middleRows<3>(kTh) = G_th * P_new.middleRows<3>(kTh);
  P.middleCols<3>(kTh) = P.middleCols<3>(kTh) * G_th.transpose();
  P = 0.5 * (P + P.transpose());
  return true;
}

msg::StateEstimate Ekf::estimate() const {
  msg::StateEstimate s;
  if (size_ == 0) return s;
  const Entry& e = buffer_[newest_slot()];
  s.header.stamp_ns = e.stamp_ns;
  s.valid = initialized_;
  if (!initialized_) return s;
  s.p_WB = e.x.p_WB;
  s.v_WB = e.x.v_WB;
  s.q_WB = e.x.q_WB;
  s.b_a = e.x.b_a;
  s.b_g = e.x.b_g;
  s.omega_B = e.has_imu ? Eigen::Vector3d(e.omega_B - e.x.b_g) : Eigen::Vector3d::Zero();
  s.sigma_p = e.P.diagonal().segment<3>(kP).cwiseSqrt();
  return s;
}

}  // namespace swiftlet::estimation
