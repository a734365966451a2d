// SPDX-License-Identifier: Apache-2.0
#include "pipelines/control/rotor_overlap.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace swiftlet::control {

double disk_overlap_fraction(double d_m, double r_m) {
  if (!(r_m > 0.0) || d_m >= 2.0 * r_m) return 0.0;
  const double d = std::max(0.0, d_m);
  const double lens = 2.0 * r_m * r_m * std::acos(d / (2.0 * r_m)) - 0.5 * d * std::sqrt(4.0 * r_m * r_m - d * d);
  return lens / (std::numbers::pi * r_m * r_m);
}

double disk_over_square_fraction(const Eigen::Vector2d& c, double r_m, double h_m) {
  const double x0 = std::max(c.x() - r_m, -h_m), x1 = std::min(c.x() + r_m, h_m);
  if (!(r_m > 0.0) || x1 <= x0) return 0.0;
  // The chord length inside |y| <= h at abscissa x, integrated by the midpoint rule: 64 columns
  // put the error far below the model's own (a 0.1 % of the disk at the radii we fly).
  constexpr int kColumns = 64;
  const double dx = (x1 - x0) / kColumns;
  double area = 0.0;
  for (int k = 0; k < kColumns; ++k) {
    const double x = x0 + (k + 0.5) * dx - c.x();
    const double half = std::sqrt(std::max(0.0, r_m * r_m - x * x));
    area += std::max(0.0, std::min(c.y() + half, h_m) - std::max(c.y() - half, -h_m)) * dx;
  }
  return area / (std::numbers::pi * r_m * r_m);
}

std::array<double, 4> rotor_thrust_efficiency(const msg::VehicleDescription& v,
                                              const std::array<Eigen::Vector3d, 4>& r_rotor_B) {
  std::array<double, 4> eta{1.0, 1.0, 1.0, 1.0};
  if (v.overlap_loss_rotor == 0.0 && v.overlap_loss_body == 0.0) return eta;
  for (size_t i = 0; i < 4; ++i) {
    double loss = v.overlap_loss_body * disk_over_square_fraction(r_rotor_B[i].head<2>(), v.r_rot_m, 0.5 * v.l_body_m);
    for (size_t j = 0; j < 4; ++j) {
      // The lower propeller of a pair works in the other's wake; at one height both share it.
      const double dz = r_rotor_B[j].z() - r_rotor_B[i].z();
      if (j == i || dz < 0.0) continue;
      const double share = dz > 0.0 ? 1.0 : 0.5;
      loss += share * v.overlap_loss_rotor *
              disk_overlap_fraction((r_rotor_B[i].head<2>() - r_rotor_B[j].head<2>()).norm(), v.r_rot_m);
    }
    eta[i] = std::clamp(1.0 - loss, kMinEfficiency, 1.0);
  }
  return eta;
}

}  // namespace swiftlet::control
