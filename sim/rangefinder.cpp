// SPDX-License-Identifier: Apache-2.0
#include "sim/rangefinder.hpp"

#include <cmath>

#include "core/msg/time.hpp"

namespace swiftlet::sim {

double ray_to_pad_or_ground(const Eigen::Vector3d& o, const Eigen::Vector3d& d, const PlatformState* pad,
                            double pad_size_m, double ground_z_m) {
  if (d.z() >= -1e-9) return -1.0;
  if (pad != nullptr && o.z() > pad->p_W.z()) {
    const double t = (o.z() - pad->p_W.z()) / -d.z();
    const Eigen::Vector3d h = o + t * d - pad->p_W;
    // Into the pad's own frame (x along its heading) to test the square.
    const double c = std::cos(pad->theta_rad), s = std::sin(pad->theta_rad);
    const double lx = c * h.x() + s * h.y(), ly = -s * h.x() + c * h.y();
    if (std::abs(lx) <= 0.5 * pad_size_m && std::abs(ly) <= 0.5 * pad_size_m) return t;
  }
  return (o.z() - ground_z_m) / -d.z();
}

bool Rangefinder::sample(int64_t t_ns, const Eigen::Vector3d& p_WB, const Eigen::Quaterniond& q_WB,
                         const PlatformState* pad, double pad_size_m, msg::RangeSample& out) {
  if (t_ns < next_ns_) return false;
  next_ns_ = t_ns + s_to_ns(1.0 / params_.rate_hz);
  const Eigen::Vector3d o = p_WB + q_WB * params_.p_BR_m;
  const Eigen::Vector3d down = q_WB * Eigen::Vector3d(0.0, 0.0, -1.0);
  const double t = ray_to_pad_or_ground(o, down, pad, pad_size_m, 0.0);
  const double r = t - params_.mount_height_m + params_.sigma_m * normal_(rng_);
  out = {};
  out.header.stamp_ns = t_ns;
  out.header.seq = seq_++;
  out.range_m = r;
  out.valid = t >= 0.0 && r >= params_.min_range_m && r <= params_.max_range_m;
  return true;
}

}  // namespace swiftlet::sim
