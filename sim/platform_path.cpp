// SPDX-License-Identifier: Apache-2.0
#include "sim/platform_path.hpp"

#include <cmath>
#include <numbers>
#include <random>

namespace swiftlet::sim {

namespace {

// Arc of signed curvature sign/r from (p0, th0) over arc length s: position, heading.
void arc(const Eigen::Vector2d& p0, double th0, double r, double sign, double s, Eigen::Vector2d& p, double& th) {
  const double dth = sign * s / r;
  th = th0 + dth;
  // Centre of the turn is r to the left (sign +1) or right (-1) of the direction of travel.
  const Eigen::Vector2d left(-std::sin(th0), std::cos(th0));
  const Eigen::Vector2d c = p0 + sign * r * left;
  const Eigen::Vector2d rel0 = p0 - c;
  const double cs = std::cos(dth), sn = std::sin(dth);
  p = c + Eigen::Vector2d(cs * rel0.x() - sn * rel0.y(), sn * rel0.x() + cs * rel0.y());
}

}  // namespace

const char* to_string(PlatformParams::Path path) {
  switch (path) {
    case PlatformParams::Path::Line:
      return "line";
    case PlatformParams::Path::Circle:
      return "circle";
    case PlatformParams::Path::Figure8:
      return "figure8";
  }
  return "?";
}

PlatformParams randomized(const PlatformParams& params, uint64_t seed) {
  std::mt19937_64 rng(seed);
  const auto uniform = [&rng] { return static_cast<double>(rng() >> 11) * 0x1.0p-53; };
  PlatformParams out = params;
  const double r = params.start_jitter_m * std::sqrt(uniform());  // uniform over the disc
  const double phi = 2.0 * std::numbers::pi * uniform();
  out.start_W.x() += r * std::cos(phi);
  out.start_W.y() += r * std::sin(phi);
  out.heading_deg += params.heading_jitter_deg * (2.0 * uniform() - 1.0);
  out.start_jitter_m = 0.0;
  out.heading_jitter_deg = 0.0;
  return out;
}

PlatformState PlatformPath::at(double t_s) const {
  const double v = params_.speed_mps;
  const double s = v * std::max(t_s, 0.0);
  const double th0 = params_.heading_deg * std::numbers::pi / 180.0;
  const Eigen::Vector2d p0 = params_.start_W.head<2>();
  const double r = params_.radius_m;
  Eigen::Vector2d p = p0;
  double th = th0;
  double omega = 0.0;
  switch (params_.path) {
    case PlatformParams::Path::Line:
      p = p0 + s * Eigen::Vector2d(std::cos(th0), std::sin(th0));
      break;
    case PlatformParams::Path::Circle:
      arc(p0, th0, r, 1.0, s, p, th);
      omega = v / r;
      break;
    case PlatformParams::Path::Figure8: {
      // Left lobe counter-clockwise, then the right lobe clockwise, through p0 each lap.
      const double lap = 2.0 * std::numbers::pi * r;
      const double s_eight = std::fmod(s, 2.0 * lap);
      if (s_eight < lap) {
        arc(p0, th0, r, 1.0, s_eight, p, th);
        omega = v / r;
      } else {
        arc(p0, th0 + 2.0 * std::numbers::pi, r, -1.0, s_eight - lap, p, th);  // θ continuous
        omega = -v / r;
      }
      break;
    }
  }
  PlatformState out;
  out.p_W = Eigen::Vector3d(p.x(), p.y(), params_.start_W.z() + params_.pad_height_m);
  out.theta_rad = th;
  out.omega_radps = omega;
  out.v_W = Eigen::Vector3d(v * std::cos(th), v * std::sin(th), 0.0);
  return out;
}

}  // namespace swiftlet::sim
