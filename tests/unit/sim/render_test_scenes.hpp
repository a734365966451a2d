// SPDX-License-Identifier: Apache-2.0
// Cameras and scenes shared by the renderer tests: the landing view (752x480 down-looking
// pinhole, f = 376 px, over the pad on the textured ground) and the gap view (752x480 180°
// equidistant fisheye looking forward). SWIFTLET_RENDER_PREVIEW=DIR writes test images to DIR.
#pragma once
#include <cstdlib>
#include <string>

#include <opencv2/imgcodecs.hpp>

#include "core/msg/camera.hpp"
#include "sim/render/camera_renderer.hpp"
#include "sim/render/image_views.hpp"
#include "sim/render/surfaces.hpp"
#include "sim/render/tag_texture.hpp"

namespace swiftlet::sim::render_test {

inline msg::CameraDescription down_camera() {
  msg::CameraDescription c;
  c.fx_px = c.fy_px = 376.0;
  c.cx_px = 375.5;
  c.cy_px = 239.5;
  c.p_BC_m = Eigen::Vector3d(0.0, 0.0, -0.05);
  c.tilt_down_deg = 90.0;
  return c;
}

inline msg::CameraDescription fisheye_camera() {
  msg::CameraDescription c;
  c.model = msg::CameraDescription::Model::Equidistant;
  c.fx_px = c.fy_px = 240.0 / (M_PI / 2.0) * 1.1;  // the 180° circle slightly wider than the image height
  c.cx_px = 375.5;
  c.cy_px = 239.5;
  c.fov_deg = 180.0;
  c.p_BC_m = Eigen::Vector3d(0.1, 0.0, 0.0);
  return c;
}

// Body pose at p_WB with yaw, level.
inline Eigen::Isometry3d body_pose(const Eigen::Vector3d& p_WB, double yaw_rad = 0.0) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T.translation() = p_WB;
  return T;
}

// Ground plus the landing pad with its top face at pad_height_m, centred at the origin.
inline Scene landing_scene(LandingPad* pad_out = nullptr, double pad_height_m = 0.4, bool nested = true) {
  Scene scene;
  add_ground(scene, GroundParams{});
  LandingPadParams pp;
  pp.nested = nested;
  const LandingPad pad = add_landing_pad(scene, pp, body_pose(Eigen::Vector3d(0.0, 0.0, pad_height_m)));
  if (pad_out != nullptr) *pad_out = pad;
  return scene;
}

inline void maybe_write_preview(const GrayImage& im, const std::string& name) {
  const char* dir = std::getenv("SWIFTLET_RENDER_PREVIEW");
  if (dir == nullptr || *dir == '\0') return;
  cv::imwrite(std::string(dir) + "/" + name, as_mat(im));
}

}  // namespace swiftlet::sim::render_test
