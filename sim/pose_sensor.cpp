// SPDX-License-Identifier: Apache-2.0
#include "sim/pose_sensor.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

#include "core/msg/time.hpp"

namespace swiftlet::sim {

PoseSensor::PoseSensor(const msg::PoseSensorSpec& spec, const VioDegradationParams& degradation, uint64_t seed)
    : spec_(spec), degradation_(degradation), rng_(seed), latency_ns_(s_to_ns(spec.latency_s)) {
  // Captures in flight at once: latency / period, plus margin for a late pop.
  const auto n = static_cast<size_t>(std::ceil(spec.latency_s * spec.rate_hz)) + 4;
  ring_.resize(n);
}

void PoseSensor::set_world(const LandmarkWorld& world, const msg::CameraDescription& camera) {
  world_ = world;
  camera_ = camera;
  landmarks_ = world.n_landmarks > 0;
}

bool PoseSensor::track(const PlantState& s) {
  if (vio_.track_lost) return false;
  const double dt = vio_.captures > 1 ? ns_to_s(s.t_ns - last_capture_ns_) : 0.0;
  last_capture_ns_ = s.t_ns;
  if (vio_.captures == 1) last_seen_ns_ = s.t_ns;  // tracking starts with the first capture
  if (any_landmark_in_view(camera_, s.p_WB, s.q_WB, degradation_.landmark_min_depth_m, world_)) {
    degraded_ = false;
    last_seen_ns_ = s.t_ns;
    // Features again: velocity is observable and re-converges, the position offset is not.
    const double decay = std::exp(-dt / degradation_.recovery_tau_s);
    drift_v_W_ *= decay;
    vio_.drift_W += drift_v_W_ * dt;
    vio_.max_drift_m = std::max(vio_.max_drift_m, vio_.drift_W.norm());
    drift_sigma_m_ *= decay;
    degraded_for_s_ = 0.0;
    return true;
  }
  degraded_ = true;
  ++vio_.degraded_captures;
  vio_.degraded_s += dt;
  degraded_for_s_ += dt;
  // The VIO's own covariance grows with the drift's spread (σ T^1.5/√3 for a velocity random walk).
  const double spread = degradation_.drift_rw_mps_per_sqrt_s * std::pow(degraded_for_s_, 1.5) / std::sqrt(3.0);
  drift_sigma_m_ = std::max(drift_sigma_m_, spread);
  const double nx = normal_(rng_), ny = normal_(rng_), nz = normal_(rng_);
  drift_v_W_ += degradation_.drift_rw_mps_per_sqrt_s * std::sqrt(dt) * Eigen::Vector3d(nx, ny, nz);
  vio_.drift_W += drift_v_W_ * dt;
  vio_.max_drift_m = std::max(vio_.max_drift_m, vio_.drift_W.norm());
  if (ns_to_s(s.t_ns - last_seen_ns_) >= degradation_.lost_after_s) {
    vio_.track_lost = true;
    vio_.lost_at_ns = s.t_ns;
    return false;
  }
  return true;
}

void PoseSensor::observe(const PlantState& s) {
  if (!started_) {
    started_ = true;
    t_first_ns_ = s.t_ns;
  }
  // Capture times on the grid t_first + k / rate, computed from k so rounding never accumulates.
  const auto next_ns = t_first_ns_ + std::llround(static_cast<double>(n_captures_) * 1e9 /
                                                  spec_.rate_hz);
  if (s.t_ns < next_ns) return;
  ++n_captures_;
  if (landmarks_) {
    ++vio_.captures;
    if (!track(s)) {
      ++vio_.dropped_captures;
      return;
    }
  }
  const double gain = degraded_ ? degradation_.degraded_noise_gain : 1.0;
  const double sigma_p = gain * spec_.sigma_p_m, sigma_q = gain * spec_.sigma_q_rad;

  msg::PoseMeasurement z;
  z.header.stamp_ns = s.t_ns;
  z.header.seq = seq_++;
  const double nx = normal_(rng_), ny = normal_(rng_), nz = normal_(rng_);
  z.p_WB = s.p_WB + sigma_p * Eigen::Vector3d(nx, ny, nz);
  if (landmarks_) z.p_WB += vio_.drift_W;
  const double rx = normal_(rng_), ry = normal_(rng_), rz = normal_(rng_);
  const Eigen::Vector3d dtheta_B = sigma_q * Eigen::Vector3d(rx, ry, rz);
  const double angle = dtheta_B.norm();
  const Eigen::Quaterniond dq =
      angle > 0.0 ? Eigen::Quaterniond(Eigen::AngleAxisd(angle, dtheta_B / angle))
                  : Eigen::Quaterniond::Identity();
  z.q_WB = (s.q_WB * dq).normalized();
  // The VIO reports its grown uncertainty (so the EKF follows the drift instead of gating it),
  // but not the drift itself: it does not know it.
  z.sigma_p_m = landmarks_ ? sigma_p + drift_sigma_m_ : sigma_p;
  z.sigma_q_rad = sigma_q;
  z.has_attitude = true;

  if (size_ == ring_.size()) {
    head_ = (head_ + 1) % ring_.size();
    --size_;
  }
  ring_[(head_ + size_) % ring_.size()] = z;
  ++size_;
}

bool PoseSensor::pop_ready(int64_t now_ns, msg::PoseMeasurement& out) {
  if (size_ == 0 || ring_[head_].header.stamp_ns + latency_ns_ > now_ns) return false;
  out = ring_[head_];
  head_ = (head_ + 1) % ring_.size();
  --size_;
  return true;
}

}  // namespace swiftlet::sim
