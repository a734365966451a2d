// SPDX-License-Identifier: Apache-2.0
// A static obstacle for App. C's closed-loop validation (sim only, `pillar.*`): a vertical pillar of
// square section 2 r_o standing on the fly-to-goal line, and what App. C's sensor model says of it
// (Sec. C.2.1): it is seen once its near face is within the sensing range s of the vehicle's front,
// and the vehicle — the square of half-size r_v around its centre — hits it where the two squares
// overlap. The range oracle (PillarOracleTask) turns the first into detections; the scorer
// (PillarScorerTask) checks the second on every truth sample. Pure geometry, W frame, z up.
#pragma once
#include <algorithm>
#include <array>
#include <cmath>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "core/msg/obstacle_detection.hpp"

namespace swiftlet::sim {

struct PillarParams {
  bool enabled = false;
  Eigen::Vector2d p_W_m = Eigen::Vector2d(14.0, 0.0);  // its axis on the ground, W
  double half_width_m = 0.25;   // r_o: half the square section's side
  double height_m = 6.0;        // from the ground
  double range_m = 4.0;         // s: the oracle's sensing range, the vehicle's front to the pillar's face
  double rate_hz = 1000.0;      // the oracle's detections, as the event detector's (one per packet)
  double vehicle_radius_m = 0.25;  // r_v: half the 50 cm tip-to-tip diagonal (C.5)

  template <class V> void visit(V& v) {
    v.flag("enabled", enabled, "a static pillar on the fly-to-goal line, seen by a range oracle (needs dodge.detector=external)");
    v.num("p_W_m", p_W_m, -1.0e4, 1.0e4, "the pillar's axis on the ground, W x y, m");
    v.num("half_width_m", half_width_m, 0.01, 10.0, "r_o: half the side of its square section, m");
    v.num("height_m", height_m, 0.1, 1000.0, "its height above the ground, m");
    v.num("range_m", range_m, 0.1, 100.0, "s: the oracle sees it once its face is this close to the vehicle's front, m");
    v.num("rate_hz", rate_hz, 1.0, 10000.0, "the oracle's detection rate, Hz");
    v.num("vehicle_radius_m", vehicle_radius_m, 0.0, 5.0, "r_v: the vehicle's half-size in the hit test and the range, m");
  }
};

// The horizontal gap between the vehicle's square (half-size r_v, axes of W) and the pillar's
// section: the Chebyshev distance of the centres minus both half-sizes (< 0: they overlap).
// Flying along W x at the pillar this is App. C's longitudinal distance to the obstacle.
inline double pillar_gap_m(const PillarParams& p, const Eigen::Vector3d& p_WB) {
  const Eigen::Vector2d d = (p_WB.head<2>() - p.p_W_m).cwiseAbs();
  return d.maxCoeff() - p.half_width_m - p.vehicle_radius_m;
}

// The vehicle overlaps the pillar: both horizontal gaps closed and below its top.
inline bool pillar_hit(const PillarParams& p, const Eigen::Vector3d& p_WB) {
  const Eigen::Vector2d d = (p_WB.head<2>() - p.p_W_m).cwiseAbs();
  const double reach = p.half_width_m + p.vehicle_radius_m;
  return d.x() < reach && d.y() < reach && p_WB.z() < p.height_m + p.vehicle_radius_m;
}

// The oracle's observation of the pillar for a vehicle at p_WB with camera pose T_WC: the part of the
// pillar level with the vehicle, its six D.12 points the section's four side midpoints and ±1 m
// along the axis (their minimum-volume ellipsoid has semi-axes r_o, r_o, 1 m: it touches the
// section's faces, so its half-width across the line is the r_o the side-step has to clear). Image quantities are left empty: the oracle has no image.
inline msg::ObstacleObservation pillar_observation(const PillarParams& p, const Eigen::Vector3d& p_WB,
                                                   const Eigen::Isometry3d& T_WC) {
  const double z = std::clamp(p_WB.z(), 0.0, p.height_m);
  const Eigen::Vector3d c_W(p.p_W_m.x(), p.p_W_m.y(), z);
  const double r = p.half_width_m;
  const std::array<Eigen::Vector3d, 6> points_W = {c_W + Eigen::Vector3d(r, 0, 0), c_W - Eigen::Vector3d(r, 0, 0),
                                                   c_W + Eigen::Vector3d(0, r, 0), c_W - Eigen::Vector3d(0, r, 0),
                                                   c_W + Eigen::Vector3d(0, 0, 1), c_W - Eigen::Vector3d(0, 0, 1)};
  const Eigen::Isometry3d T_CW = T_WC.inverse();
  msg::ObstacleObservation o;
  o.depth_source = msg::ObstacleDepthSource::KnownSize;
  o.p_C = T_CW * c_W;
  o.depth_m = o.p_C.z();
  o.size_m = 2.0 * r;
  for (size_t i = 0; i < points_W.size(); ++i) o.points_C[i] = T_CW * points_W[i];
  return o;
}

}  // namespace swiftlet::sim
