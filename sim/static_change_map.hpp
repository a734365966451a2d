// SPDX-License-Identifier: Apache-2.0
// Where a moving camera's view of the static world can change (sim only; the event camera's
// "render only where the brightness can change").
//
// A camera that moved from the pose of a reference render by at most m pixels of image motion
// (any scene point's projection moved by at most m) sees at each pixel p what the reference
// showed within m pixels of p, or something from outside the reference's view where p is within
// m of the border. So a pixel whose m-neighbourhood in the reference is uniform to within a
// tolerance cannot have changed by more than the tolerance: it needs no new render. The map keeps
// the reference's per-tile minimum and maximum log intensity; `changeable` dilates them by m
// (whole tiles, plus a pixel for the renderer's anti-aliasing and texture filtering) and marks
// the tiles whose neighbourhood spans more than the tolerance, and the border band.
//
// MotionBound turns a camera pose change into that m for any camera model: the largest image
// motion per radian of rotation and per metre of translation (at a given nearest depth), from the
// model's own projection (first order, maximized over a grid of pixels including the border and
// corners, where a wide pinhole moves most).
#pragma once
#include <cstdint>
#include <vector>

#include <Eigen/Geometry>

#include "core/msg/camera.hpp"
#include "sim/render/gray_image.hpp"
#include "sim/render/row_spans.hpp"

namespace swiftlet::sim {

class MotionBound {
 public:
  explicit MotionBound(const msg::CameraDescription& camera);
  // Largest image motion, px, of a point at least min_depth_m away when the camera moves from
  // T_a to T_b.
  double px(const Eigen::Isometry3d& T_a, const Eigen::Isometry3d& T_b, double min_depth_m) const;
  double px_per_rad() const { return px_per_rad_; }
  double px_per_m_at_1m() const { return px_per_m_; }

 private:
  double px_per_rad_ = 0.0;  // rotation
  double px_per_m_ = 0.0;    // translation, for a point 1 m away
};

class StaticChangeMap {
 public:
  static constexpr int kTile = 8;  // px

  StaticChangeMap(int width, int height);
  // The reference: a full render, through the emulator's log lookup table.
  void reset(const GrayImage& image, const float* log_lut);
  bool valid() const { return valid_; }
  // Adds to `out` every tile that can have changed by more than tolerance (log intensity) under
  // motion_px of image motion since the reference.
  void changeable(double motion_px, double tolerance, RowSpans& out);

 private:
  int width_, height_, tiles_x_, tiles_y_;
  std::vector<float> lo_, hi_;        // per tile, of the reference
  std::vector<float> lo_row_, hi_row_;  // dilated along x (scratch)
  bool valid_ = false;
};

}  // namespace swiftlet::sim
