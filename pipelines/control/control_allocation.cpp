// SPDX-License-Identifier: Apache-2.0
#include "pipelines/control/control_allocation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/LU>

namespace swiftlet::control {
namespace {
// Slack for a rotor the trade-off direction does not move: rounding must not make it infeasible.
constexpr double kSlackN = 1e-9;
}  // namespace

bool ControlAllocation::set_model(const Eigen::Matrix4d& allocation, double f_min_N,
                                  double f_max_N) {
  if (!allocation.allFinite() || !(f_max_N > f_min_N)) return false;
  const Eigen::FullPivLU<Eigen::Matrix4d> lu(allocation);
  // Relative singularity test: the smallest pivot against the largest.
  const double max_pivot = lu.maxPivot();
  const double min_pivot = std::abs(lu.matrixLU().diagonal()(3));
  if (!(max_pivot > 0.0) || min_pivot < 1e-9 * max_pivot) return false;
  inverse_ = lu.inverse();
  f_min_N_ = f_min_N;
  f_max_N_ = f_max_N;
  return true;
}

bool ControlAllocation::scale_interval(const Eigen::Vector4d& f0, const Eigen::Vector4d& d,
                                       double& lo, double& hi) const {
  lo = 0.0;
  hi = 1.0;
  for (int i = 0; i < 4; ++i) {
    const double to_min = f_min_N_ - f0(i);
    const double to_max = f_max_N_ - f0(i);
    if (d(i) > 0.0) {
      lo = std::max(lo, to_min / d(i));
      hi = std::min(hi, to_max / d(i));
    } else if (d(i) < 0.0) {
      lo = std::max(lo, to_max / d(i));
      hi = std::min(hi, to_min / d(i));
    } else if (to_min > kSlackN || to_max < -kSlackN) {
      return false;
    }
  }
  return lo <= hi;
}

bool ControlAllocation::min_shift(const Eigen::Vector4d& f0, double& t) const {
  const Eigen::Vector4d e = inverse_.col(0);
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 4; ++i) {
    const double to_min = f_min_N_ - f0(i);
    const double to_max = f_max_N_ - f0(i);
    if (e(i) > 0.0) {
      lo = std::max(lo, to_min / e(i));
      hi = std::min(hi, to_max / e(i));
    } else if (e(i) < 0.0) {
      lo = std::max(lo, to_max / e(i));
      hi = std::min(hi, to_min / e(i));
    } else if (to_min > kSlackN || to_max < -kSlackN) {
      return false;
    }
  }
  if (lo > hi) return false;
  t = std::clamp(0.0, lo, hi);
  return true;
}

AllocationResult ControlAllocation::solve(double thrust_N, const Eigen::Vector3d& tau_B) const {
  AllocationResult r;
  if (!std::isfinite(thrust_N) || !tau_B.allFinite()) {
    r.f_N.setConstant(f_min_N_);
    r.saturated = true;
    r.yaw_scale = 0.0;
    r.roll_pitch_scale = 0.0;
    return r;
  }
  // f is linear in the wrench: split it into the parts the policy trades against each other.
  const Eigen::Vector4d f_thrust = inverse_.col(0) * thrust_N;
  const Eigen::Vector4d f_rp = inverse_.col(1) * tau_B.x() + inverse_.col(2) * tau_B.y();
  const Eigen::Vector4d f_yaw = inverse_.col(3) * tau_B.z();
  const Eigen::Vector4d f0 = f_thrust + f_rp;

  double s_lo = 0.0;
  double s_hi = 1.0;
  if (scale_interval(f0, f_yaw, s_lo, s_hi)) {
    // Feasible yaw fractions form an interval; deliver as much of tau_z as fits.
    r.yaw_scale = s_hi;
    r.f_N = f0 + s_hi * f_yaw;
    r.saturated = s_hi < 1.0;
  } else {
    r.saturated = true;
    r.yaw_scale = 0.0;
    double t = 0.0;
    if (min_shift(f0, t)) {
      r.thrust_shift_N = t;
      r.f_N = f0 + t * inverse_.col(0);
    } else {
      // Roll/pitch cannot be met at any thrust: the largest fraction s of it that fits with some
      // thrust shift. The feasible (s, t) set is a convex polygon containing s = 0 whenever any
      // thrust fits, so its projection on s is an interval [0, s_max]: bisect for s_max.
      double lo = 0.0;
      double hi = 1.0;
      double t_lo = 0.0;
      if (min_shift(f_thrust, t_lo)) {
        for (int it = 0; it < 40; ++it) {
          const double mid = 0.5 * (lo + hi);
          double t_mid = 0.0;
          if (min_shift(f_thrust + mid * f_rp, t_mid)) {
            lo = mid;
            t_lo = t_mid;
          } else {
            hi = mid;
          }
        }
        r.roll_pitch_scale = lo;
        r.thrust_shift_N = t_lo;
        r.f_N = f_thrust + lo * f_rp + t_lo * inverse_.col(0);
      } else {
        r.roll_pitch_scale = 0.0;
        r.f_N = f_thrust;  // clipped below
      }
    }
  }
  // Final guard against rounding (and the degenerate branches above).
  r.f_N = r.f_N.cwiseMax(f_min_N_).cwiseMin(f_max_N_);
  return r;
}

}  // namespace swiftlet::control
