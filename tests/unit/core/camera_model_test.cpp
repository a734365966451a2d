// SPDX-License-Identifier: Apache-2.0
// msg::CameraDescription: pinhole and equidistant projection at known values, project/unproject
// round trips over the field of view, the visibility contract of project(p, min_depth, px), the
// mounting T_BC, and the YAML keys (model defaults to pinhole).
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "core/msg/camera.hpp"
#include "core/param_loader.hpp"

namespace swiftlet::msg {
namespace {

CameraDescription fisheye() {
  CameraDescription c;
  c.model = CameraDescription::Model::Equidistant;
  c.fx_px = 150.0;
  c.fy_px = 152.0;
  c.cx_px = 376.5;
  c.cy_px = 239.5;
  c.fov_deg = 180.0;
  return c;
}

TEST(CameraModel, PinholeKnownValues) {
  CameraDescription c;  // f = 300, c = (376, 240)
  EXPECT_TRUE(c.project(Eigen::Vector3d(0.0, 0.0, 2.0)).isApprox(Eigen::Vector2d(376.0, 240.0)));
  const Eigen::Vector2d px = c.project(Eigen::Vector3d(0.5, -0.2, 2.0));
  EXPECT_NEAR(px.x(), 376.0 + 300.0 * 0.25, 1e-12);
  EXPECT_NEAR(px.y(), 240.0 - 300.0 * 0.1, 1e-12);
  const Eigen::Vector3d r = c.unproject(Eigen::Vector2d(676.0, 240.0));  // 45° to the right
  EXPECT_NEAR(r.x(), std::sqrt(0.5), 1e-12);
  EXPECT_NEAR(r.z(), std::sqrt(0.5), 1e-12);
}

TEST(CameraModel, EquidistantKnownValues) {
  const CameraDescription c = fisheye();
  // r = f theta: the ray at 90° to the right lands f pi / 2 from the principal point.
  Eigen::Vector2d px = c.project(Eigen::Vector3d(1.0, 0.0, 0.0));
  EXPECT_NEAR(px.x(), 376.5 + 150.0 * M_PI / 2.0, 1e-9);
  EXPECT_NEAR(px.y(), 239.5, 1e-9);
  px = c.project(Eigen::Vector3d(0.0, 1.0, 1.0));  // 45° down
  EXPECT_NEAR(px.y(), 239.5 + 152.0 * M_PI / 4.0, 1e-9);
  EXPECT_TRUE(c.project(Eigen::Vector3d(0.0, 0.0, 3.0)).isApprox(Eigen::Vector2d(376.5, 239.5)));
  // Near the axis the model tends to the pinhole of the same focal length.
  px = c.project(Eigen::Vector3d(1e-7, 2e-7, 1.0));
  EXPECT_NEAR(px.x(), 376.5 + 150.0 * 1e-7, 1e-9);
  EXPECT_NEAR(px.y(), 239.5 + 152.0 * 2e-7, 1e-9);
  // Behind the lens (theta > 90°) is outside a 180° field of view.
  EXPECT_TRUE(c.in_fov(Eigen::Vector3d(1.0, 0.0, 0.0)));
  EXPECT_FALSE(c.in_fov(Eigen::Vector3d(1.0, 0.0, -0.01)));
}

TEST(CameraModel, RoundTripsOverTheFieldOfView) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (const CameraDescription& c : {CameraDescription{}, fisheye()}) {
    for (int i = 0; i < 2000; ++i) {
      // Pixel -> ray -> pixel, over the whole image (the fisheye only inside its circle).
      const Eigen::Vector2d px(0.5 * (u(rng) + 1.0) * c.width_px, 0.5 * (u(rng) + 1.0) * c.height_px);
      if (!c.pixel_in_fov(px)) continue;
      const Eigen::Vector3d ray = c.unproject(px);
      EXPECT_NEAR(ray.norm(), 1.0, 1e-12);
      EXPECT_LT((c.project(ray) - px).norm(), 1e-9);
      EXPECT_LT((c.project(3.7 * ray) - px).norm(), 1e-9);  // depth does not matter
      // Point -> pixel -> ray: the ray is the point's direction.
      Eigen::Vector3d p(u(rng), u(rng), u(rng));
      if (!c.in_fov(p) || p.norm() < 1e-3) continue;
      if (c.model == CameraDescription::Model::Pinhole && p.z() < 0.05) continue;
      EXPECT_LT((c.unproject(c.project(p)) - p.normalized()).norm(), 1e-9);
    }
  }
}

TEST(CameraModel, VisibilityContractOfProject) {
  Eigen::Vector2d px;
  const CameraDescription pin;
  EXPECT_TRUE(pin.project(Eigen::Vector3d(0.0, 0.0, 1.0), 0.1, px));
  EXPECT_FALSE(pin.project(Eigen::Vector3d(0.0, 0.0, 0.05), 0.1, px));  // closer than min depth
  EXPECT_FALSE(pin.project(Eigen::Vector3d(5.0, 0.0, 1.0), 0.1, px));   // off the image
  const CameraDescription fe = fisheye();
  // A point beside the lens (z = 0.02 m) is visible to the fisheye: the range counts, not depth.
  EXPECT_TRUE(fe.project(Eigen::Vector3d(0.0, 0.5, 0.02), 0.1, px));
  EXPECT_NEAR(px.y(), 239.5 + 152.0 * std::atan2(0.5, 0.02), 1e-9);
  EXPECT_FALSE(fe.project(Eigen::Vector3d(0.0, 0.05, 0.02), 0.1, px));
  EXPECT_FALSE(fe.project(Eigen::Vector3d(0.0, 0.5, -0.02), 0.1, px));  // behind the lens
  CameraDescription narrow = fisheye();
  narrow.fov_deg = 120.0;
  EXPECT_TRUE(narrow.in_fov(Eigen::Vector3d(std::tan(59.0 * M_PI / 180.0), 0.0, 1.0)));
  EXPECT_FALSE(narrow.in_fov(Eigen::Vector3d(std::tan(61.0 * M_PI / 180.0), 0.0, 1.0)));
  EXPECT_FALSE(narrow.pixel_in_fov(Eigen::Vector2d(376.5 + 150.0 * 61.0 * M_PI / 180.0, 239.5)));
}

TEST(CameraModel, MountingLooksDownAt90DegTilt) {
  CameraDescription c;
  c.tilt_down_deg = 90.0;
  c.p_BC_m = Eigen::Vector3d(0.0, 0.0, -0.05);
  const Eigen::Isometry3d T = c.T_BC();
  EXPECT_TRUE((T.linear().col(2) - Eigen::Vector3d(0.0, 0.0, -1.0)).norm() < 1e-12);  // z_C = -z_B
  EXPECT_TRUE((T.linear().col(0) - Eigen::Vector3d(0.0, -1.0, 0.0)).norm() < 1e-12);  // x_C = -y_B
  EXPECT_NEAR(T.linear().determinant(), 1.0, 1e-12);
  EXPECT_TRUE(T.translation().isApprox(c.p_BC_m));
  // A point 2 m below the body projects onto the principal point.
  const Eigen::Vector3d p_C = T.inverse() * Eigen::Vector3d(0.0, 0.0, -2.0);
  EXPECT_TRUE(c.project(p_C).isApprox(Eigen::Vector2d(c.cx_px, c.cy_px)));
}

CameraDescription load(const std::string& yaml, std::vector<std::string>& errors) {
  CameraDescription c;
  errors.clear();
  read_params(YAML::Load(yaml), ParamOrigins{"camera.yaml", {}}, c, errors, "camera.");
  return c;
}

TEST(CameraModel, YamlKeysAreBackwardCompatible) {
  std::vector<std::string> errors;
  CameraDescription c = load("{width_px: 640, fx_px: 250.0, tilt_down_deg: 45.0}", errors);
  EXPECT_TRUE(errors.empty());
  EXPECT_EQ(c.model, CameraDescription::Model::Pinhole);
  EXPECT_EQ(c.width_px, 640);
  c = load("{model: equidistant, fov_deg: 180.0, fx_px: 152.0}", errors);
  EXPECT_TRUE(errors.empty());
  EXPECT_EQ(c.model, CameraDescription::Model::Equidistant);
  c = load("{model: kannala}", errors);
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_NE(errors[0].find("camera.model"), std::string::npos) << errors[0];
  EXPECT_NE(errors[0].find("pinhole|equidistant"), std::string::npos) << errors[0];
}

}  // namespace
}  // namespace swiftlet::msg
