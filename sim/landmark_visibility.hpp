// SPDX-License-Identifier: Apache-2.0
// What the vehicle's camera sees of a few world landmarks (light spots, feature centroids): the
// pinhole projection of msg::CameraDescription from the true pose, minus landmarks hidden behind
// vertical walls. The pose sensor's VIO degradation (no landmark in view) and the PAMPC scorer's
// point-of-interest visibility both ask this, so they agree. Fixed capacity: nothing allocates.
#pragma once
#include <array>
#include <cmath>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "core/msg/camera.hpp"

namespace swiftlet::sim {

// A vertical rectangle standing on the segment from_W → to_W (z of from_W is its bottom).
struct Wall {
  Eigen::Vector3d from_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d to_W = Eigen::Vector3d::Zero();
  double height_m = 0.0;

  // Does the open segment a → b pass through the wall?
  bool blocks(const Eigen::Vector3d& a, const Eigen::Vector3d& b) const {
    const Eigen::Vector2d e = (to_W - from_W).head<2>();
    const Eigen::Vector2d n(-e.y(), e.x());  // horizontal normal of the wall's plane
    const double da = n.dot(a.head<2>() - from_W.head<2>()), db = n.dot(b.head<2>() - from_W.head<2>());
    if ((da > 0.0) == (db > 0.0)) return false;  // both ends on one side (or in the plane)
    const double t = da / (da - db);
    const Eigen::Vector3d x = a + t * (b - a);
    const double along = e.dot(x.head<2>() - from_W.head<2>()) / e.squaredNorm();
    return t > 0.0 && t < 1.0 && along >= 0.0 && along <= 1.0 && x.z() >= from_W.z() && x.z() <= from_W.z() + height_m;
  }
};

struct LandmarkWorld {
  static constexpr int kMaxLandmarks = 8;
  static constexpr int kMaxWalls = 4;
  std::array<Eigen::Vector3d, kMaxLandmarks> landmarks_W{};
  int n_landmarks = 0;
  std::array<Wall, kMaxWalls> walls{};
  int n_walls = 0;

  bool add_landmark(const Eigen::Vector3d& p_W) {
    if (n_landmarks == kMaxLandmarks) return false;
    landmarks_W[static_cast<size_t>(n_landmarks++)] = p_W;
    return true;
  }
  bool add_wall(const Wall& w) {
    if (n_walls == kMaxWalls) return false;
    walls[static_cast<size_t>(n_walls++)] = w;
    return true;
  }
  bool occluded(const Eigen::Vector3d& from_W, const Eigen::Vector3d& to_W) const {
    for (int i = 0; i < n_walls; ++i) {
      if (walls[static_cast<size_t>(i)].blocks(from_W, to_W)) return true;
    }
    return false;
  }
};

// The textured take-off pad as a landmark: on the floor (z = 0), ahead_m ahead of the start
// position along the start heading. With the camera 45° down it stays in view from the ground
// up through a vertical climb to about 2.5 m, so the VIO initializes and climbs on it.
inline Eigen::Vector3d takeoff_pad_W(const Eigen::Vector3d& p0_W, double yaw0_rad, double ahead_m) {
  return Eigen::Vector3d(p0_W.x() + ahead_m * std::cos(yaw0_rad), p0_W.y() + ahead_m * std::sin(yaw0_rad), 0.0);
}

// Pixel of p_W in the camera of a body at (p_WB, q_WB); false when behind the camera (depth
// <= min_depth_m), outside the image or behind a wall of `world`.
inline bool landmark_in_view(const msg::CameraDescription& cam, const Eigen::Vector3d& p_WB,
                             const Eigen::Quaterniond& q_WB, const Eigen::Vector3d& p_W, double min_depth_m,
                             const LandmarkWorld& world, Eigen::Vector2d& px) {
  const Eigen::Matrix3d R_WB = q_WB.toRotationMatrix();
  const Eigen::Vector3d p_WC = p_WB + R_WB * cam.p_BC_m;
  const Eigen::Vector3d p_C = (R_WB * cam.R_BC()).transpose() * (p_W - p_WC);
  return cam.project(p_C, min_depth_m, px) && !world.occluded(p_WC, p_W);
}

// Is any landmark of `world` in view?
inline bool any_landmark_in_view(const msg::CameraDescription& cam, const Eigen::Vector3d& p_WB,
                                 const Eigen::Quaterniond& q_WB, double min_depth_m, const LandmarkWorld& world) {
  Eigen::Vector2d px;
  for (int i = 0; i < world.n_landmarks; ++i) {
    const Eigen::Vector3d& p_W = world.landmarks_W[static_cast<size_t>(i)];
    if (landmark_in_view(cam, p_WB, q_WB, p_W, min_depth_m, world, px)) return true;
  }
  return false;
}

}  // namespace swiftlet::sim
