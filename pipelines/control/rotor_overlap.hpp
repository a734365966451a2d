// SPDX-License-Identifier: Apache-2.0
// Thrust lost to overlap (E.4.2). Folded arms bring propellers over each other and over the
// central body: "when two propellers overlap, the thrust produced by the lower one depends on the
// vertical offset ... and the percentage of overlap" (Nandakumar et al., cited as [135]: ~5 % for
// the lower propeller at 30 % of the radius and a 2 cm offset), and in O "each propeller has a
// 30 % overlap with the main frame", which costs O the most. The thesis gives no model, so ours
// is the simplest that reproduces those two facts: rotor i keeps the share
//   eta_i = 1 - k_rotor * sum_{j above i} A(disk_i ∩ disk_j) / A(disk)
//             - k_body  * A(disk_i ∩ body footprint) / A(disk),
// overlaps taken in the arm plane (the propellers are 2 cm apart, the body a box), clamped to
// [kMinEfficiency, 1]. k_rotor = 0.73 gives 5 % at a 30 %-of-radius overlap (lens area 6.8 % of
// the disk); k_body = 1: the frame stops the downwash it covers. Pure, allocation-free.
#pragma once
#include <array>

#include <Eigen/Core>

#include "core/msg/vehicle.hpp"

namespace swiftlet::control {

inline constexpr double kMinEfficiency = 0.2;

// Area of the lens where two disks of radius r with centres d apart overlap, over the disk's area.
double disk_overlap_fraction(double d_m, double r_m);
// Share of a disk (centre c, radius r) that lies over the axis-aligned square |x|, |y| <= h.
double disk_over_square_fraction(const Eigen::Vector2d& c, double r_m, double half_side_m);

// eta_i for rotor hubs at r_rotor_B (E.12, z included: the lower of a pair is the one that loses).
std::array<double, 4> rotor_thrust_efficiency(const msg::VehicleDescription& vehicle,
                                              const std::array<Eigen::Vector3d, 4>& r_rotor_B);

}  // namespace swiftlet::control
