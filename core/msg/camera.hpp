// SPDX-License-Identifier: Apache-2.0
// A vehicle's camera (config/vehicles/*.yaml, section `camera`): the projection model with its
// intrinsics, image size and the mounting T_BC. Forward cameras pitched down by a tilt cover every
// platform of the thesis: gap (A.4.1, forward 180° fisheye), PAMPC (B.5.1, 45° down) and landing
// (F.3, 90° = looking down).
// Frames (DESIGN §7): C has z on the optical axis, x right (= -y_B for a forward camera), y down.
// Pixel coordinates follow OpenCV: (0, 0) is the centre of the top-left pixel.
//
// Models: `pinhole` (u = fx x/z + cx) and `equidistant` fisheye (r = f theta, theta the angle of
// the ray to the optical axis; the image of a ray at theta lies at distance f theta from the
// principal point, per axis scaled by fx, fy). The fisheye sees rays up to fov_deg/2 off the axis,
// i.e. up to the half-space in front of the lens at 180°.
#pragma once
#include <cmath>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace swiftlet::msg {

struct CameraDescription {
  enum class Model { Pinhole, Equidistant };

  Model model = Model::Pinhole;
  int width_px = 752;
  int height_px = 480;
  double fx_px = 300.0;
  double fy_px = 300.0;
  double cx_px = 376.0;
  double cy_px = 240.0;
  double fov_deg = 180.0;  // equidistant only: full field of view of the lens (the image circle)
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
  Eigen::Isometry3d T_BC() const {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = R_BC();
    T.translation() = p_BC_m;
    return T;
  }

  // Largest angle between a visible ray and the optical axis, rad (pinhole: below 90°).
  double max_ray_angle_rad() const {
    return model == Model::Equidistant ? 0.5 * fov_deg * M_PI / 180.0 : 0.5 * M_PI;
  }
  // Whether the direction p_C is inside the lens' field of view (not yet the image bounds).
  bool in_fov(const Eigen::Vector3d& p_C) const {
    if (model == Model::Pinhole) return p_C.z() > 0.0;
    return p_C.squaredNorm() > 0.0 && std::atan2(std::hypot(p_C.x(), p_C.y()), p_C.z()) <= max_ray_angle_rad() + 1e-12;
  }
  bool in_image(const Eigen::Vector2d& px) const {
    return px.x() >= 0.0 && px.y() >= 0.0 && px.x() < width_px && px.y() < height_px;
  }

  // Pixel of a point (or direction) in C, the bare model without any bounds check. Pinhole needs
  // z > 0; equidistant is defined for every direction except the -z axis.
  Eigen::Vector2d project(const Eigen::Vector3d& p_C) const {
    if (model == Model::Pinhole) {
      return Eigen::Vector2d(fx_px * p_C.x() / p_C.z() + cx_px, fy_px * p_C.y() / p_C.z() + cy_px);
    }
    const double rho = std::hypot(p_C.x(), p_C.y());
    // theta / rho -> 1 / z on the axis; the series keeps the division well defined there.
    const double theta = std::atan2(rho, p_C.z());
    const double k = rho > 1e-9 * std::abs(p_C.z()) ? theta / rho : 1.0 / p_C.z();
    return Eigen::Vector2d(fx_px * k * p_C.x() + cx_px, fy_px * k * p_C.y() + cy_px);
  }

  // Unit ray in C through a pixel (the inverse of project() on its domain).
  Eigen::Vector3d unproject(const Eigen::Vector2d& px) const {
    const double mx = (px.x() - cx_px) / fx_px, my = (px.y() - cy_px) / fy_px;
    if (model == Model::Pinhole) return Eigen::Vector3d(mx, my, 1.0).normalized();
    const double theta = std::hypot(mx, my);
    const double s = theta > 1e-9 ? std::sin(theta) / theta : 1.0;
    return Eigen::Vector3d(s * mx, s * my, std::cos(theta));
  }
  // Whether a pixel's ray is inside the field of view (fisheye: inside the image circle).
  bool pixel_in_fov(const Eigen::Vector2d& px) const {
    if (model == Model::Pinhole) return true;
    return std::hypot((px.x() - cx_px) / fx_px, (px.y() - cy_px) / fy_px) <= max_ray_angle_rad();
  }

  // Pixel of a point in C; false when it is not visible: pinhole: depth z <= min_depth_m;
  // equidistant: range |p_C| <= min_depth_m or outside the field of view; both: off the image.
  bool project(const Eigen::Vector3d& p_C, double min_depth_m, Eigen::Vector2d& px) const {
    if (model == Model::Pinhole) {
      if (p_C.z() <= min_depth_m) return false;
    } else if (p_C.norm() <= min_depth_m || !in_fov(p_C)) {
      return false;
    }
    px = project(p_C);
    return in_image(px);
  }

  template <class V> void visit(V& v) {
    v.choice("model", model, {{"pinhole", Model::Pinhole}, {"equidistant", Model::Equidistant}},
             "projection: pinhole | equidistant (fisheye, r = f theta)");
    v.num("width_px", width_px, 1, 8192, "image width, px");
    v.num("height_px", height_px, 1, 8192, "image height, px");
    v.num("fx_px", fx_px, 1.0, 1e5, "focal length x, px");
    v.num("fy_px", fy_px, 1.0, 1e5, "focal length y, px");
    v.num("cx_px", cx_px, -1e4, 1e4, "principal point x, px");
    v.num("cy_px", cy_px, -1e4, 1e4, "principal point y, px");
    v.num("fov_deg", fov_deg, 1.0, 180.0, "equidistant only: full field of view of the lens, deg");
    v.num("p_BC_m", p_BC_m, -2.0, 2.0, "camera position in B, m");
    v.num("tilt_down_deg", tilt_down_deg, -90.0, 90.0, "optical axis pitched below body x, deg (90: down)");
  }
};

}  // namespace swiftlet::msg
