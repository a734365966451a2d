// SPDX-License-Identifier: Apache-2.0
// A vehicle's camera (config/vehicles/*.yaml, section `camera`): pinhole intrinsics, image size
// and the mounting T_BC. Forward cameras pitched down by a tilt cover every platform of the
// thesis: gap (A.4.1, forward), PAMPC (B.5.1, 45° down) and landing (F.3, 90° = looking down).
// Frames (DESIGN §7): C has z on the optical axis, x right (= -y_B for a forward camera), y down.
#pragma once
#include <cmath>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace swiftlet::msg {

struct CameraDescription {
  int width_px = 752;
  int height_px = 480;
  double fx_px = 300.0;
  double fy_px = 300.0;
  double cx_px = 376.0;
  double cy_px = 240.0;
  Eigen::Vector3d p_BC_m = Eigen::Vector3d(0.05, 0.0, 0.0);
  double tilt_down_deg = 0.0;  // optical axis below body x; 90 looks along -z_B

  // Columns are x_C, y_C, z_C in B.
  Eigen::Matrix3d R_BC() const {
    const double t = tilt_down_deg * M_PI / 180.0;
    const double ct = std::cos(t), st = std::sin(t);
    Eigen::Matrix3d R;
    R.col(0) = Eigen::Vector3d(0.0, -1.0, 0.0);
    R.col(1) = Eigen::Vector3d(-st, 0.0, -ct);
    R.col(2) = Eigen::Vector3d(ct, 0.0, -st);
    return R;
  }
  // q_BC as (w, x, y, z).
  Eigen::Vector4d q_BC_wxyz() const {
    const Eigen::Quaterniond q(R_BC());
    return Eigen::Vector4d(q.w(), q.x(), q.y(), q.z());
  }
  // Pixel of a point in C; false when it is behind the camera (depth <= min_depth_m) or off the image.
  bool project(const Eigen::Vector3d& p_C, double min_depth_m, Eigen::Vector2d& px) const {
    if (p_C.z() <= min_depth_m) return false;
    px = Eigen::Vector2d(fx_px * p_C.x() / p_C.z() + cx_px, fy_px * p_C.y() / p_C.z() + cy_px);
    return px.x() >= 0.0 && px.y() >= 0.0 && px.x() < width_px && px.y() < height_px;
  }

  template <class V> void visit(V& v) {
    v.num("width_px", width_px, 1, 8192, "image width, px");
    v.num("height_px", height_px, 1, 8192, "image height, px");
    v.num("fx_px", fx_px, 1.0, 1e5, "focal length x, px");
    v.num("fy_px", fy_px, 1.0, 1e5, "focal length y, px");
    v.num("cx_px", cx_px, -1e4, 1e4, "principal point x, px");
    v.num("cy_px", cy_px, -1e4, 1e4, "principal point y, px");
    v.num("p_BC_m", p_BC_m, -2.0, 2.0, "camera position in B, m");
    v.num("tilt_down_deg", tilt_down_deg, -90.0, 90.0, "optical axis pitched below body x, deg (90: down)");
  }
};

}  // namespace swiftlet::msg
