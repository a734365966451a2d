// SPDX-License-Identifier: Apache-2.0
// Rendered views of the gap for the gap detector's tests, benchmark and CLI test: the gap_830g
// forward fisheye (read from config/vehicles/gap_830g.yaml, so the tests follow the vehicle)
// looking at the gap frame with its pattern (sim/render/gap_pattern.hpp) over the textured
// ground, and the truth: T_CG and the pattern corners' pixels.
#pragma once
#include <array>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "core/msg/camera.hpp"
#include "core/msg/gap_description.hpp"
#include "core/msg/vehicle.hpp"
#include "core/param_loader.hpp"
#include "pipelines/perception/gray_image_view.hpp"
#include "sim/render/camera_renderer.hpp"
#include "sim/render/gap_pattern.hpp"
#include "sim/render/surfaces.hpp"

namespace swiftlet::perception::testing {

inline msg::CameraDescription gap_camera() {
  const std::string path = std::string(SWIFTLET_SOURCE_DIR) + "/config/vehicles/gap_830g.yaml";
  YAML::Node root;
  std::string err;
  if (!load_yaml_file(path, root, err)) throw std::runtime_error(err);
  msg::VehicleDescription v;
  std::vector<std::string> errors;
  read_params(root, ParamOrigins{path, {}}, v, errors);
  if (!errors.empty()) throw std::runtime_error(errors.front());
  return v.camera;
}

inline msg::GapDescription gap_at(double roll_deg, double pitch_deg) {
  msg::GapDescription g;
  g.center_W = Eigen::Vector3d(8.0, 0.0, 1.6);
  g.roll_deg = roll_deg;
  g.pitch_deg = pitch_deg;
  return g;
}

inline Eigen::Isometry3d T_WG(const msg::GapDescription& g) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = g.R_WG();
  T.translation() = g.center_W;
  return T;
}

// The world of a gap test: textured ground and the gap frame.
inline sim::Scene gap_scene(const msg::GapDescription& g) {
  sim::Scene scene;
  sim::add_ground(scene, sim::GroundParams{});
  sim::add_gap_frame(scene, g);
  return scene;
}

// A level vehicle with yaw_deg whose camera sits distance_m in front of the gap's centre along
// -x_W, shifted by offset_m (along y_W, z_W).
inline Eigen::Isometry3d camera_pose(const msg::GapDescription& g, const msg::CameraDescription& cam,
                                     double distance_m, const Eigen::Vector2d& offset_m = Eigen::Vector2d::Zero(),
                                     double yaw_deg = 0.0) {
  Eigen::Isometry3d T_WB = Eigen::Isometry3d::Identity();
  T_WB.linear() = Eigen::AngleAxisd(yaw_deg * M_PI / 180.0, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Vector3d p_WC = g.center_W + Eigen::Vector3d(-distance_m, offset_m.x(), offset_m.y());
  T_WB.translation() = p_WC - T_WB.linear() * cam.p_BC_m;
  return sim::CameraRenderer::T_WC(T_WB, cam);
}

inline std::array<Eigen::Vector2d, 8> true_corners_px(const msg::GapDescription& g, const msg::CameraDescription& cam,
                                                      const Eigen::Isometry3d& T_CG) {
  std::array<Eigen::Vector2d, 8> px;
  const auto corners = g.pattern_corners_G();
  for (size_t k = 0; k < 8; ++k) px[k] = cam.project(Eigen::Vector3d(T_CG * corners[k]));
  return px;
}

inline GrayImageView view_of(const sim::GrayImage& im) {
  return GrayImageView{im.width, im.height, im.stride, im.data.data()};
}

}  // namespace swiftlet::perception::testing
