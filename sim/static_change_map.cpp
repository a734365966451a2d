// SPDX-License-Identifier: Apache-2.0
#include "sim/static_change_map.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <Eigen/Eigenvalues>

namespace swiftlet::sim {

MotionBound::MotionBound(const msg::CameraDescription& camera) {
  // Finite differences of the projection at pixels every 8 px and along the border: the largest
  // singular value of the 2x3 Jacobian is the most image motion per unit of rotation (about any
  // axis) or of translation (in any direction).
  constexpr double kStep = 1e-5;  // rad, m
  const double w = camera.width_px - 1.0, h = camera.height_px - 1.0;
  const auto largest_gain = [](const Eigen::Matrix<double, 2, 3>& J) {
    return std::sqrt(Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(J.transpose() * J, Eigen::EigenvaluesOnly)
                         .eigenvalues()
                         .maxCoeff());
  };
  const auto at = [&](double u, double v) {
    const Eigen::Vector2d px(u, v);
    if (!camera.pixel_in_fov(px)) return;
    const Eigen::Vector3d d = camera.unproject(px).normalized();
    Eigen::Matrix<double, 2, 3> J_rot, J_trans;
    for (int a = 0; a < 3; ++a) {
      const Eigen::Vector3d axis = Eigen::Vector3d::Unit(a);
      // The camera turning by +step about `axis` sees the point turned by -step.
      J_rot.col(a) = (camera.project(Eigen::AngleAxisd(-kStep, axis) * d) - px) / kStep;
      // The camera moving by +step along `axis` sees a point 1 m away move by -step.
      J_trans.col(a) = (camera.project(d - kStep * axis) - px) / kStep;
    }
    px_per_rad_ = std::max(px_per_rad_, largest_gain(J_rot));
    px_per_m_ = std::max(px_per_m_, largest_gain(J_trans));
  };
  for (double v = 0.0; v <= h; v += 8.0)
    for (double u = 0.0; u <= w; u += 8.0) at(u, v);
  for (double u = 0.0; u <= w; u += 1.0) {
    at(u, 0.0);
    at(u, h);
  }
  for (double v = 0.0; v <= h; v += 1.0) {
    at(0.0, v);
    at(w, v);
  }
  at(w, h);
  if (!(px_per_rad_ > 0.0)) throw std::invalid_argument("MotionBound: no pixel of the camera sees anything");
}

double MotionBound::px(const Eigen::Isometry3d& T_a, const Eigen::Isometry3d& T_b, double min_depth_m) const {
  const double angle = Eigen::AngleAxisd(T_a.linear().transpose() * T_b.linear()).angle();
  return px_per_rad_ * angle + px_per_m_ * (T_b.translation() - T_a.translation()).norm() / min_depth_m;
}

StaticChangeMap::StaticChangeMap(int width, int height)
    : width_(width),
      height_(height),
      tiles_x_((width + kTile - 1) / kTile),
      tiles_y_((height + kTile - 1) / kTile),
      lo_(static_cast<size_t>(tiles_x_ * tiles_y_)),
      hi_(lo_.size()),
      lo_row_(lo_.size()),
      hi_row_(lo_.size()) {}

void StaticChangeMap::reset(const GrayImage& image, const float* log_lut) {
  if (image.width != width_ || image.height != height_) {
    throw std::invalid_argument("StaticChangeMap: the reference is not of the camera's size");
  }
  std::fill(lo_.begin(), lo_.end(), 1e30f);
  std::fill(hi_.begin(), hi_.end(), -1e30f);
  for (int y = 0; y < height_; ++y) {
    const uint8_t* row = image.row(y);
    float* lo = lo_.data() + static_cast<ptrdiff_t>(y / kTile) * tiles_x_;
    float* hi = hi_.data() + static_cast<ptrdiff_t>(y / kTile) * tiles_x_;
    for (int tx = 0; tx < tiles_x_; ++tx) {
      // Min and max DN first: the log is monotonic.
      uint8_t a = 255, b = 0;
      for (int x = tx * kTile, e = std::min(width_, x + kTile); x < e; ++x) {
        a = std::min(a, row[x]);
        b = std::max(b, row[x]);
      }
      lo[tx] = std::min(lo[tx], log_lut[a]);
      hi[tx] = std::max(hi[tx], log_lut[b]);
    }
  }
  valid_ = true;
}

void StaticChangeMap::changeable(double motion_px, double tolerance, RowSpans& out) {
  if (!valid_) {
    out.fill();
    return;
  }
  // A pixel more: the renderer's anti-aliased edges and texture footprints reach past the pixel.
  const double reach = motion_px + 1.0;
  const int band = static_cast<int>(std::ceil(reach));
  // What enters the view from outside the reference: the border band.
  out.add(PixelRect{0, 0, width_ - 1, band - 1});
  out.add(PixelRect{0, height_ - band, width_ - 1, height_ - 1});
  out.add(PixelRect{0, 0, band - 1, height_ - 1});
  out.add(PixelRect{width_ - band, 0, width_ - 1, height_ - 1});
  // Tile ranges dilated by the reach in whole tiles (a tile's pixels are at most kTile - 1 from
  // its edge, so r tiles reach r * kTile pixels at least), separably: along x, then along y.
  const int r = static_cast<int>(std::ceil(reach / kTile));
  for (int ty = 0; ty < tiles_y_; ++ty) {
    const float* lo = lo_.data() + static_cast<ptrdiff_t>(ty) * tiles_x_;
    const float* hi = hi_.data() + static_cast<ptrdiff_t>(ty) * tiles_x_;
    for (int tx = 0; tx < tiles_x_; ++tx) {
      float a = 1e30f, b = -1e30f;
      for (int k = std::max(0, tx - r), e = std::min(tiles_x_ - 1, tx + r); k <= e; ++k) {
        a = std::min(a, lo[k]);
        b = std::max(b, hi[k]);
      }
      lo_row_[static_cast<size_t>(ty * tiles_x_ + tx)] = a;
      hi_row_[static_cast<size_t>(ty * tiles_x_ + tx)] = b;
    }
  }
  const auto tol = static_cast<float>(tolerance);
  for (int ty = 0; ty < tiles_y_; ++ty) {
    for (int tx = 0; tx < tiles_x_; ++tx) {
      float a = 1e30f, b = -1e30f;
      for (int k = std::max(0, ty - r), e = std::min(tiles_y_ - 1, ty + r); k <= e; ++k) {
        a = std::min(a, lo_row_[static_cast<size_t>(k * tiles_x_ + tx)]);
        b = std::max(b, hi_row_[static_cast<size_t>(k * tiles_x_ + tx)]);
      }
      if (b - a > tol) out.add(PixelRect{tx * kTile, ty * kTile, tx * kTile + kTile - 1, ty * kTile + kTile - 1});
    }
  }
}

}  // namespace swiftlet::sim
