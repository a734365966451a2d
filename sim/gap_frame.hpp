// SPDX-License-Identifier: Apache-2.0
// The gap of Appendix A in the world: a rectangular opening (width along the gap's x, height along
// its y) in a thin frame lying in the plane z_G = 0 of the gap frame G, and the collision check of
// the vehicle's real extents (propeller disks, arms, central body: control::vehicle_extent_points_B)
// against it. The vehicle
// collides when any extent point crosses the plane inside the frame's outer border but outside the
// opening; the clearance of a crossing is its distance to the opening's edge.
#pragma once
#include <array>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "core/msg/gap_description.hpp"
#include "core/msg/vehicle.hpp"

namespace swiftlet::sim {

class GapCollisionMonitor {
 public:
  GapCollisionMonitor(const msg::GapDescription& gap, std::vector<Eigen::Vector3d> points_B);
  // The extents moved (the arms folded); the same number of points, else ignored.
  void set_points_B(const std::vector<Eigen::Vector3d>& points_B);
  // Feed true poses in time order.
  void update(const Eigen::Vector3d& p_WB, const Eigen::Quaterniond& q_WB);
  bool collided() const { return collided_; }
  bool passed() const { return passed_; }            // body origin crossed the plane through the opening
  double min_clearance_m() const { return min_clearance_m_; }  // over all crossings; < 0 = hit
  // Signed distance of the body origin to the gap plane (along the gap normal), m.
  double plane_distance(const Eigen::Vector3d& p_WB) const;

 private:
  msg::GapDescription gap_;
  Eigen::Matrix3d R_WG_;
  std::vector<Eigen::Vector3d> points_B_;
  std::vector<Eigen::Vector3d> prev_G_;
  Eigen::Vector3d prev_origin_G_ = Eigen::Vector3d::Zero();
  bool has_prev_ = false;
  bool collided_ = false;
  bool passed_ = false;
  double min_clearance_m_ = 1e9;
};

}  // namespace swiftlet::sim
