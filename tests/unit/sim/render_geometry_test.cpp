// SPDX-License-Identifier: Apache-2.0
// The ray-caster against the camera model: a plane's image lies where msg::CameraDescription
// projects its border (pinhole and 180° fisheye) with anti-aliased edges whose coverage adds up
// to the projected area; textures land upright and texel-exact; the nearest surface wins; holes
// and spheres show what the model says; the fisheye sees up to 90° off its axis.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include "render_test_scenes.hpp"

namespace swiftlet::sim {
namespace {

using render_test::fisheye_camera;

RenderParams noiseless(int threads = 2) {
  RenderParams p;
  p.noise_sigma_dn = 0.0;
  p.threads = threads;
  return p;
}

Eigen::Isometry3d pose(const Eigen::Matrix3d& R, const Eigen::Vector3d& p) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = R;
  T.translation() = p;
  return T;
}

// A closed polygon in pixels and point tests against it.
struct Polygon {
  std::vector<Eigen::Vector2d> v;
  bool inside(const Eigen::Vector2d& p) const {
    bool in = false;
    for (size_t i = 0, j = v.size() - 1; i < v.size(); j = i++) {
      if ((v[i].y() > p.y()) != (v[j].y() > p.y()) &&
          p.x() < (v[j].x() - v[i].x()) * (p.y() - v[i].y()) / (v[j].y() - v[i].y()) + v[i].x()) {
        in = !in;
      }
    }
    return in;
  }
  double distance(const Eigen::Vector2d& p) const {
    double d = 1e30;
    for (size_t i = 0, j = v.size() - 1; i < v.size(); j = i++) {
      const Eigen::Vector2d e = v[i] - v[j];
      const double s = std::clamp((p - v[j]).dot(e) / e.squaredNorm(), 0.0, 1.0);
      d = std::min(d, (p - v[j] - s * e).norm());
    }
    return d;
  }
  double area() const {
    double a = 0.0;
    for (size_t i = 0, j = v.size() - 1; i < v.size(); j = i++) a += v[j].x() * v[i].y() - v[i].x() * v[j].y();
    return 0.5 * std::abs(a);
  }
};

// The image of a plane's border by the camera model (project()), densely sampled.
Polygon projected_border(const msg::CameraDescription& cam, const Eigen::Isometry3d& T_WC, const TexturedPlane& pl,
                         int per_edge) {
  const Eigen::Vector2d h = 0.5 * pl.size_m;
  const Eigen::Vector2d c[5] = {{-h.x(), -h.y()}, {h.x(), -h.y()}, {h.x(), h.y()}, {-h.x(), h.y()}, {-h.x(), -h.y()}};
  Polygon poly;
  for (int e = 0; e < 4; ++e) {
    for (int i = 0; i < per_edge; ++i) {
      const Eigen::Vector2d q = c[e] + (c[e + 1] - c[e]) * (static_cast<double>(i) / per_edge);
      poly.v.push_back(cam.project(T_WC.inverse() * (pl.T_WP * Eigen::Vector3d(q.x(), q.y(), 0.0))));
    }
  }
  return poly;
}

// Renders a white rectangle on black and compares every pixel with the projected border: 255
// inside and 0 outside beyond `band_px` of the border; the summed coverage equals the area.
void expect_plane_where_projected(const msg::CameraDescription& cam, const Eigen::Isometry3d& T_WC,
                                  const TexturedPlane& pl, int per_edge, double band_px) {
  Scene scene;
  scene.background_dn = 0.0f;
  TexturedPlane white = pl;
  white.value_dn = 255.0f;
  scene.add_plane(white);
  CameraRenderer renderer(cam, noiseless(), 0);
  const GrayImage& im = renderer.render(scene, T_WC, 0);
  const Polygon poly = projected_border(cam, T_WC, pl, per_edge);
  Eigen::Vector2d lo = poly.v[0], hi = poly.v[0];
  for (const auto& p : poly.v) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  int wrong = 0, band = 0;
  double coverage = 0.0;
  for (int y = 0; y < im.height; ++y) {
    for (int x = 0; x < im.width; ++x) {
      const Eigen::Vector2d px(x, y);
      const int v = im.at(x, y);
      coverage += v / 255.0;
      const bool near_box = px.x() > lo.x() - 2.0 && px.x() < hi.x() + 2.0 && px.y() > lo.y() - 2.0 && px.y() < hi.y() + 2.0;
      if (!near_box) {
        wrong += v != 0;
        continue;
      }
      if (poly.distance(px) <= band_px) {
        ++band;
        continue;
      }
      if (v != (poly.inside(px) ? 255 : 0)) ++wrong;
    }
  }
  EXPECT_EQ(wrong, 0);
  EXPECT_GT(band, 100);  // the plane's border crosses the image
  // Box-filtered edges: one pixel of ramp centred on the border, so the coverage is the area.
  EXPECT_NEAR(coverage, poly.area(), 0.02 * band) << "band " << band;
}

TEST(RenderGeometry, PinholePlaneLiesWhereItsCornersProject) {
  const msg::CameraDescription cam = render_test::down_camera();
  TexturedPlane pl;
  pl.size_m = Eigen::Vector2d(1.3, 0.7);
  pl.T_WP = pose((Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(0.6, Eigen::Vector3d::UnitX()))
                     .toRotationMatrix(),
                 Eigen::Vector3d(0.2, 0.1, 0.3));
  const Eigen::Isometry3d T_WC = CameraRenderer::T_WC(render_test::body_pose(Eigen::Vector3d(0.0, 0.0, 2.0), 0.3), cam);
  expect_plane_where_projected(cam, T_WC, pl, 1, 1.0);
}

TEST(RenderGeometry, FisheyePlaneLiesWhereItsBorderProjects) {
  const msg::CameraDescription cam = fisheye_camera();
  TexturedPlane pl;
  pl.size_m = Eigen::Vector2d(2.0, 1.2);
  // Close and off to the side, so its edges bend strongly in the image.
  pl.T_WP = pose((Eigen::AngleAxisd(1.2, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(1.3, Eigen::Vector3d::UnitX()))
                     .toRotationMatrix(),
                 Eigen::Vector3d(1.2, 0.9, 1.4));
  const Eigen::Isometry3d T_WC = CameraRenderer::T_WC(render_test::body_pose(Eigen::Vector3d(0.0, 0.0, 1.5)), cam);
  expect_plane_where_projected(cam, T_WC, pl, 400, 1.0);
}

TEST(RenderGeometry, TextureReadsUprightAndTexelExact) {
  // 4x4 texels of distinct values, one texel per 0.25 m, on a plane facing a forward camera.
  std::vector<uint8_t> texels(16);
  for (int i = 0; i < 16; ++i) texels[static_cast<size_t>(i)] = static_cast<uint8_t>(20 + 14 * i);
  Scene scene;
  const int tex = scene.add_texture(Texture(4, 4, texels, Texture::Wrap::Fill, Texture::Magnify::Box, 0.0f));
  TexturedPlane pl;
  pl.size_m = Eigen::Vector2d(1.0, 1.0);
  pl.texture = tex;
  pl.texture_size_m = Eigen::Vector2d(1.0, 1.0);
  // Facing the camera: z_P = -x_W (towards a camera on the -x side), y_P up, x_P = y_P x z_P.
  Eigen::Matrix3d R;
  R.col(2) = -Eigen::Vector3d::UnitX();
  R.col(1) = Eigen::Vector3d::UnitZ();
  R.col(0) = R.col(1).cross(R.col(2));
  pl.T_WP = pose(R, Eigen::Vector3d(2.0, 0.0, 1.0));
  scene.add_plane(pl);
  msg::CameraDescription cam;  // forward pinhole
  cam.fx_px = cam.fy_px = 400.0;
  cam.cx_px = 375.5;
  cam.cy_px = 239.5;
  cam.p_BC_m = Eigen::Vector3d::Zero();
  CameraRenderer renderer(cam, noiseless(), 0);
  const Eigen::Isometry3d T_WC = CameraRenderer::T_WC(render_test::body_pose(Eigen::Vector3d(0.0, 0.0, 1.0)), cam);
  const GrayImage& im = renderer.render(scene, T_WC, 0);
  for (int row = 0; row < 4; ++row) {
    for (int col = 0; col < 4; ++col) {
      // Texel (col, row) centre: x_P to the right, row 0 at the top (+y_P).
      const Eigen::Vector3d p_P(-0.375 + 0.25 * col, 0.375 - 0.25 * row, 0.0);
      const Eigen::Vector2d px = cam.project(T_WC.inverse() * (pl.T_WP * p_P));
      EXPECT_EQ(im.at(static_cast<int>(std::lround(px.x())), static_cast<int>(std::lround(px.y()))),
                texels[static_cast<size_t>(row * 4 + col)])
          << "texel " << col << "," << row;
    }
  }
  // Seen from the camera, +x_P is to the right: texel column 3 is right of column 0.
  const Eigen::Vector2d left = cam.project(T_WC.inverse() * (pl.T_WP * Eigen::Vector3d(-0.4, 0.0, 0.0)));
  const Eigen::Vector2d right = cam.project(T_WC.inverse() * (pl.T_WP * Eigen::Vector3d(0.4, 0.0, 0.0)));
  EXPECT_LT(left.x(), right.x());
}

TEST(RenderGeometry, NearestSurfaceHolesAndSpheres) {
  const msg::CameraDescription cam = render_test::down_camera();
  Scene scene;
  scene.background_dn = 0.0f;
  TexturedPlane floor;  // 50 DN floor at z = 0
  floor.size_m = Eigen::Vector2d(20.0, 20.0);
  floor.value_dn = 50.0f;
  scene.add_plane(floor);
  TexturedPlane board;  // 150 DN board at z = 0.5 with a 0.4 x 0.2 m hole
  board.size_m = Eigen::Vector2d(1.0, 1.0);
  board.hole_m = Eigen::Vector2d(0.4, 0.2);
  board.value_dn = 150.0f;
  board.T_WP.translation() = Eigen::Vector3d(0.0, 0.0, 0.5);
  scene.add_plane(board);
  scene.spheres.push_back(Sphere{Eigen::Vector3d(0.6, 0.6, 1.0), 0.15, 240.0f});
  scene.ambient = 1.0f;  // unshaded: the whole disc shows the albedo
  CameraRenderer renderer(cam, noiseless(), 0);
  const Eigen::Isometry3d T_WC = CameraRenderer::T_WC(render_test::body_pose(Eigen::Vector3d(0.0, 0.0, 3.0)), cam);
  const GrayImage& im = renderer.render(scene, T_WC, 0);
  const auto at = [&](const Eigen::Vector3d& p_W) {
    const Eigen::Vector2d px = cam.project(T_WC.inverse() * p_W);
    if (!cam.in_image(px)) return -1;
    return static_cast<int>(im.at(static_cast<int>(std::lround(px.x())), static_cast<int>(std::lround(px.y()))));
  };
  EXPECT_EQ(at(Eigen::Vector3d(0.35, 0.0, 0.5)), 150);   // board over the floor
  EXPECT_EQ(at(Eigen::Vector3d(0.0, 0.0, 0.0)), 50);     // floor through the hole
  EXPECT_EQ(at(Eigen::Vector3d(0.15, 0.05, 0.0)), 50);   // still inside the hole
  EXPECT_EQ(at(Eigen::Vector3d(0.0, 0.3, 0.5)), 150);    // board beside the hole
  EXPECT_EQ(at(Eigen::Vector3d(1.2, 0.0, 0.0)), 50);     // floor beyond the board
  EXPECT_EQ(at(Eigen::Vector3d(0.6, 0.6, 1.15)), 240);   // sphere top
  // The silhouette: the pixels whose ray (camera model) lies within the sphere's angular radius,
  // up to a pixel's angle (1/376 rad) of anti-aliased rim.
  const Eigen::Vector3d c_C = T_WC.inverse() * Eigen::Vector3d(0.6, 0.6, 1.0);
  const double cone = std::asin(0.15 / c_C.norm()), pix = 1.0 / 376.0;
  int inside = 0, wrong = 0;
  for (int y = 0; y < im.height; ++y) {
    for (int x = 0; x < im.width; ++x) {
      const double angle = std::acos(std::clamp(cam.unproject(Eigen::Vector2d(x, y)).dot(c_C.normalized()), -1.0, 1.0));
      if (angle < cone - pix) {
        ++inside;
        wrong += im.at(x, y) != 240;
      } else if (angle > cone + pix && angle < cone + 10.0 * pix) {
        wrong += im.at(x, y) > 150;
      }
    }
  }
  EXPECT_GT(inside, 1000);
  EXPECT_EQ(wrong, 0);
}

TEST(RenderGeometry, FisheyeSeesNinetyDegreesOffAxisAndIsDarkOutsideItsCircle) {
  const msg::CameraDescription cam = fisheye_camera();
  Scene scene = render_test::landing_scene();
  add_walls(scene, Eigen::Vector2d(-6.0, -5.0), Eigen::Vector2d(8.0, 5.0), 3.0);
  // A gap-like frame ahead: a checkered board with the 0.8 x 0.28 m opening, rolled 30°.
  const int checker = scene.add_texture(make_checker_texture(25.0, 230.0));
  TexturedPlane frame;
  frame.size_m = Eigen::Vector2d(1.2, 0.7);
  frame.hole_m = Eigen::Vector2d(0.8, 0.28);
  frame.texture = checker;
  frame.texture_size_m = Eigen::Vector2d(0.1, 0.1);
  Eigen::Matrix3d R;
  R.col(2) = -Eigen::Vector3d::UnitX();
  R.col(1) = Eigen::AngleAxisd(M_PI / 6.0, Eigen::Vector3d::UnitX()) * Eigen::Vector3d::UnitZ();
  R.col(0) = R.col(1).cross(R.col(2));
  frame.T_WP = pose(R, Eigen::Vector3d(3.0, 0.0, 1.5));
  scene.add_plane(frame);
  scene.spheres.push_back(Sphere{Eigen::Vector3d(2.0, -1.0, 1.2), 0.12, 230.0f});
  // A white marker plane 89° to the left of the optical axis, 1 m away.
  TexturedPlane marker;
  marker.size_m = Eigen::Vector2d(0.3, 0.3);
  marker.value_dn = 255.0f;
  Eigen::Matrix3d Rm;
  Rm.col(2) = -Eigen::Vector3d::UnitY();
  Rm.col(1) = Eigen::Vector3d::UnitZ();
  Rm.col(0) = Rm.col(1).cross(Rm.col(2));
  const double a = 89.0 * M_PI / 180.0;
  marker.T_WP = pose(Rm, Eigen::Vector3d(0.1 + std::cos(a), std::sin(a), 1.5));
  scene.add_plane(marker);
  RenderParams rp;
  CameraRenderer renderer(cam, rp, 4);
  const Eigen::Isometry3d T_WC = CameraRenderer::T_WC(render_test::body_pose(Eigen::Vector3d(0.0, 0.0, 1.5)), cam);
  const GrayImage& im = renderer.render(scene, T_WC, 0);
  render_test::maybe_write_preview(im, "render_fisheye.png");
  const Eigen::Vector2d px = cam.project(T_WC.inverse() * marker.T_WP.translation());
  EXPECT_NEAR(px.x(), cam.cx_px - cam.fx_px * a, 1.0);  // left edge of the circle
  EXPECT_GT(im.at(static_cast<int>(std::lround(px.x())), static_cast<int>(std::lround(px.y()))), 240);
  // Image corners are outside the 180° circle: black up to the noise.
  EXPECT_LT(im.at(0, 0), 10);
  EXPECT_LT(im.at(im.width - 1, im.height - 1), 10);
  // The opening shows the wall behind it, not the frame.
  const Eigen::Vector2d hole = cam.project(T_WC.inverse() * frame.T_WP.translation());
  const int wall_or_ground = im.at(static_cast<int>(std::lround(hole.x())), static_cast<int>(std::lround(hole.y())));
  EXPECT_GT(wall_or_ground, 40);
  EXPECT_LT(wall_or_ground, 220);
}


// Every pixel away from edges shows the surface a brute-force double-precision ray cast finds
// first (constant-valued planes and unshaded spheres): checks the per-plane screen boxes (also
// of planes partly behind the camera), the hole, the nearest-hit order and both camera models.
TEST(RenderGeometry, MatchesABruteForceRayCast) {
  Scene scene;
  scene.background_dn = 10.0f;
  scene.ambient = 1.0f;
  TexturedPlane ground;
  ground.size_m = Eigen::Vector2d(30.0, 30.0);
  ground.value_dn = 60.0f;
  scene.add_plane(ground);
  add_walls(scene, Eigen::Vector2d(-4.0, -3.0), Eigen::Vector2d(5.0, 3.0), 2.5);
  for (int i = 1; i <= 4; ++i) {
    scene.planes[static_cast<size_t>(i)].texture = -1;
    scene.planes[static_cast<size_t>(i)].value_dn = 60.0f + 20.0f * static_cast<float>(i);
  }
  TexturedPlane frame;
  frame.size_m = Eigen::Vector2d(1.2, 0.7);
  frame.hole_m = Eigen::Vector2d(0.8, 0.28);
  frame.value_dn = 190.0f;
  Eigen::Matrix3d R;
  R.col(2) = -Eigen::Vector3d::UnitX();
  R.col(1) = Eigen::AngleAxisd(0.6, Eigen::Vector3d::UnitX()) * Eigen::Vector3d::UnitZ();
  R.col(0) = R.col(1).cross(R.col(2));
  frame.T_WP = pose(R, Eigen::Vector3d(2.0, 0.3, 1.4));
  scene.add_plane(frame);
  scene.spheres.push_back(Sphere{Eigen::Vector3d(1.2, -0.8, 1.0), 0.2, 230.0f});
  scene.spheres.push_back(Sphere{Eigen::Vector3d(-1.0, 1.0, 0.6), 0.3, 250.0f});

  // Nearest hit along a unit ray from o (W), its distance, and the margin in metres (across the
  // ray) from the nearest edge that could blend into this pixel: the hit surface's own border
  // and the silhouettes of surfaces the ray just misses in front of the hit.
  const auto cast = [&](const Eigen::Vector3d& o, const Eigen::Vector3d& d, double& t_best, double& margin) {
    float value = scene.background_dn;
    t_best = 1e30;
    double own = 1e30;
    std::vector<std::pair<double, double>> misses;  // (t, margin)
    for (const TexturedPlane& p : scene.planes) {
      const Eigen::Vector3d n = p.T_WP.linear().col(2);
      const double denom = n.dot(d);
      if (std::abs(denom) < 1e-12) continue;
      const double t = n.dot(p.T_WP.translation() - o) / denom;
      if (t <= 1e-3) continue;
      const Eigen::Vector3d q = p.T_WP.inverse() * (o + t * d);
      const double a = std::abs(q.x()), b = std::abs(q.y());
      double m = std::min(0.5 * p.size_m.x() - a, 0.5 * p.size_m.y() - b);
      if (p.hole_m.x() > 0.0) m = std::min(m, std::max(a - 0.5 * p.hole_m.x(), b - 0.5 * p.hole_m.y()));
      const double across = std::abs(m) * std::abs(denom);  // edge distance seen across the ray
      if (m < 0.0) {
        misses.emplace_back(t, across);
        continue;
      }
      if (t < t_best) {
        t_best = t;
        own = across;
        value = p.value_dn;
      }
    }
    for (const Sphere& s : scene.spheres) {
      const Eigen::Vector3d c = s.center_W - o;
      const double tc = c.dot(d), rho = std::sqrt(std::max(0.0, c.squaredNorm() - tc * tc));
      if (tc <= 0.0) continue;
      if (rho >= s.radius_m) {
        misses.emplace_back(tc, rho - s.radius_m);
        continue;
      }
      const double t = tc - std::sqrt(s.radius_m * s.radius_m - rho * rho);
      if (t < t_best) {
        t_best = t;
        own = s.radius_m - rho;
        value = s.albedo_dn;
      }
    }
    margin = own;
    for (const auto& [t, m] : misses)
      if (t < t_best) margin = std::min(margin, m);
    return value;
  };

  struct View {
    msg::CameraDescription cam;
    Eigen::Isometry3d T_WB;
  };
  Eigen::Isometry3d tilted = render_test::body_pose(Eigen::Vector3d(0.2, -0.3, 1.3), 0.4);
  tilted.linear() = tilted.linear() * Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX()).toRotationMatrix();
  const View views[] = {{fisheye_camera(), render_test::body_pose(Eigen::Vector3d(0.0, 0.0, 1.5))},
                        {fisheye_camera(), tilted},
                        {fisheye_camera(), render_test::body_pose(Eigen::Vector3d(3.5, 1.0, 1.0), 2.5)},
                        {render_test::down_camera(), render_test::body_pose(Eigen::Vector3d(1.0, 0.0, 2.4), 0.7)},
                        {msg::CameraDescription{}, tilted}};
  for (const View& view : views) {
    CameraRenderer renderer(view.cam, noiseless(), 0);
    const Eigen::Isometry3d T_WC = CameraRenderer::T_WC(view.T_WB, view.cam);
    const GrayImage& im = renderer.render(scene, T_WC, 0);
    const double pix = 1.0 / std::min(view.cam.fx_px, view.cam.fy_px);
    int checked = 0, wrong = 0;
    for (int y = 0; y < im.height; y += 2) {
      for (int x = 0; x < im.width; x += 2) {
        const Eigen::Vector2d px(x, y);
        if (!view.cam.pixel_in_fov(px)) continue;
        const Eigen::Vector3d d = T_WC.linear() * view.cam.unproject(px);
        double t, margin;
        const float want = cast(T_WC.translation(), d, t, margin);
        // Skip pixels within 3 px of an edge (the margin is across the ray; the pixel at the
        // blending surface's distance t_m spans t_m / f, bounded here by the hit's distance).
        if (margin < 3.0 * pix * std::min(t, 1e3)) continue;
        ++checked;
        wrong += std::abs(static_cast<float>(im.at(x, y)) - want) > 0.5f;
      }
    }
    EXPECT_GT(checked, 30000);
    EXPECT_EQ(wrong, 0) << "view " << (&view - views);
  }
}

}  // namespace
}  // namespace swiftlet::sim
