// SPDX-License-Identifier: Apache-2.0
#include "sim/pose_sensor.hpp"

#include <cmath>

#include <Eigen/Geometry>

namespace swiftlet::sim {

PoseSensor::PoseSensor(const PoseSensorParams& params, uint64_t seed)
    : params_(params), rng_(seed), latency_ns_(std::llround(params.latency_s * 1e9)) {
  // Captures in flight at once: latency / period, plus margin for a late pop.
  const auto n = static_cast<size_t>(std::ceil(params.latency_s * params.rate_hz)) + 4;
  ring_.resize(n);
}

void PoseSensor::observe(const PlantState& s) {
  if (!started_) {
    started_ = true;
    t_first_ns_ = s.t_ns;
  }
  // Capture times on the grid t_first + k / rate, computed from k so rounding never accumulates.
  const auto next_ns = t_first_ns_ + std::llround(static_cast<double>(n_captures_) * 1e9 /
                                                  params_.rate_hz);
  if (s.t_ns < next_ns) return;
  ++n_captures_;

  msg::PoseMeasurement z;
  z.header.stamp_ns = s.t_ns;
  z.header.seq = seq_++;
  const double nx = normal_(rng_), ny = normal_(rng_), nz = normal_(rng_);
  z.p_WB = s.p_WB + params_.sigma_p_m * Eigen::Vector3d(nx, ny, nz);
  const double rx = normal_(rng_), ry = normal_(rng_), rz = normal_(rng_);
  const Eigen::Vector3d dtheta_B = params_.sigma_q_rad * Eigen::Vector3d(rx, ry, rz);
  const double angle = dtheta_B.norm();
  const Eigen::Quaterniond dq =
      angle > 0.0 ? Eigen::Quaterniond(Eigen::AngleAxisd(angle, dtheta_B / angle))
                  : Eigen::Quaterniond::Identity();
  z.q_WB = (s.q_WB * dq).normalized();
  z.sigma_p_m = params_.sigma_p_m;
  z.sigma_q_rad = params_.sigma_q_rad;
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
