// SPDX-License-Identifier: Apache-2.0
// "Render only where the brightness can change" (sim/static_change_map.hpp, render/row_spans.hpp):
// row runs merge and never shrink what was asked for; MotionBound bounds the true image motion of
// random small moves at every pixel; the change map leaves uniform regions out and keeps
// textured ones with their dilation and the border band.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "core/msg/event_camera_rig.hpp"
#include "sim/render/row_spans.hpp"
#include "sim/static_change_map.hpp"

namespace swiftlet::sim {
namespace {

bool covered(const RowSpans& s, int x, int y) {
  for (int k = 0; k < s.runs(y); ++k) {
    if (x >= s.run(y, k).x0 && x <= s.run(y, k).x1) return true;
  }
  return false;
}

TEST(RowSpans, RunsMergeSortedAndCoverEverythingAdded) {
  RowSpans s(100, 10);
  EXPECT_TRUE(s.empty());
  s.add(PixelRect{10, 2, 19, 3});
  s.add(PixelRect{40, 2, 49, 2});
  s.add(PixelRect{20, 2, 25, 2});  // touches the first run: one run 10..25
  ASSERT_EQ(s.runs(2), 2);
  EXPECT_EQ(s.run(2, 0).x0, 10);
  EXPECT_EQ(s.run(2, 0).x1, 25);
  EXPECT_EQ(s.run(2, 1).x0, 40);
  EXPECT_EQ(s.runs(3), 1);
  EXPECT_EQ(s.area(), 16 + 10 + 10);
  EXPECT_EQ(s.bounds(), (PixelRect{10, 2, 49, 3}));
  // Past kMaxRuns the narrowest gap closes: nothing added is lost, the area counts the gap.
  RowSpans t(100, 1);
  const int starts[] = {0, 20, 30, 60, 90};
  int64_t area = 0;
  for (int x : starts) {
    t.add(PixelRect{x, 0, x + 4, 0});
    area += 5;
  }
  ASSERT_EQ(t.runs(0), RowSpans::kMaxRuns);
  EXPECT_EQ(t.area(), area + 5);  // 20..24 and 30..34 merged over the gap 25..29
  for (int x : starts) {
    for (int i = 0; i < 5; ++i) EXPECT_TRUE(covered(t, x + i, 0));
  }
  for (int k = 1; k < t.runs(0); ++k) EXPECT_GT(t.run(0, k).x0, t.run(0, k - 1).x1 + 1);
  t.fill();
  EXPECT_TRUE(t.full());
  EXPECT_EQ(t.runs(0), 1);
  RowSpans u(100, 10);
  u.add(PixelRect{-5, -5, 200, 200});  // clipped
  EXPECT_TRUE(u.full());
}

// Random small rotations and translations: at every pixel the displacement of a point at the
// nearest depth stays within the bound (which is first order: allow 1 % for the second).
void expect_bounds_motion(const msg::CameraDescription& cam) {
  const MotionBound bound(cam);
  EXPECT_GE(bound.px_per_rad(), 0.99 * cam.fx_px);  // at least the motion on the axis
  std::mt19937 rng(3);
  std::normal_distribution<double> n(0.0, 1.0);
  const double min_depth = 1.0;
  double worst = 0.0;
  for (int trial = 0; trial < 200; ++trial) {
    Eigen::Isometry3d T_b = Eigen::Isometry3d::Identity();
    const Eigen::Vector3d w(n(rng), n(rng), n(rng)), t(n(rng), n(rng), n(rng));
    T_b.linear() = Eigen::AngleAxisd(2e-3 * std::abs(n(rng)), w.normalized()).toRotationMatrix();
    T_b.translation() = 2e-3 * std::abs(n(rng)) * t.normalized();
    const double m = bound.px(Eigen::Isometry3d::Identity(), T_b, min_depth);
    for (int v = 0; v < cam.height_px; v += 4) {
      for (int u = 0; u < cam.width_px; u += 4) {
        const Eigen::Vector2d px(u, v);
        if (!cam.pixel_in_fov(px)) continue;
        const Eigen::Vector3d p_C = min_depth * cam.unproject(px).normalized();  // the point, camera a = world
        const Eigen::Vector2d moved = cam.project(T_b.inverse() * p_C);
        worst = std::max(worst, (moved - px).norm() / m);
      }
    }
  }
  EXPECT_LE(worst, 1.01);
  EXPECT_GT(worst, 0.3);  // and not wildly loose
}

TEST(MotionBound, BoundsTheImageMotionOfEveryPixel) {
  expect_bounds_motion(msg::qvga_pinhole(90.0, Eigen::Vector3d::Zero()));
  expect_bounds_motion(msg::EventCameraRig{}.stereo_top);  // 80°
}

TEST(StaticChangeMap, UniformRegionsAreLeftOutTexturedOnesDilated) {
  constexpr int w = 160, h = 120;
  GrayImage im(w, h);
  std::fill(im.data.begin(), im.data.end(), uint8_t{200});  // "sky"
  // A textured patch: tiles (10..11, 6..7) of 8 px.
  for (int y = 48; y < 64; ++y)
    for (int x = 80; x < 96; ++x) im.row(y)[x] = static_cast<uint8_t>((x * 37 + y * 11) % 256);
  std::array<float, 256> lut{};
  for (int v = 0; v < 256; ++v) lut[static_cast<size_t>(v)] = std::log(v / 255.0f + 1e-3f);
  StaticChangeMap map(w, h);
  RowSpans s(w, h);
  map.changeable(0.5, 0.0, s);
  EXPECT_TRUE(s.full());  // no reference yet: everything
  map.reset(im, lut.data());
  s.clear();
  map.changeable(0.5, 0.0, s);  // reach 1.5 px: one tile of dilation, a 2 px border band
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const bool border = x < 2 || y < 2 || x >= w - 2 || y >= h - 2;
      const bool near_patch = x >= 72 && x < 104 && y >= 40 && y < 72;
      EXPECT_EQ(covered(s, x, y), border || near_patch) << x << "," << y;
    }
  }
  // More motion reaches further; a tolerance above the patch's spread leaves it out too.
  s.clear();
  map.changeable(10.0, 0.0, s);
  EXPECT_TRUE(covered(s, 64, 40));
  EXPECT_FALSE(covered(s, 40, 40));
  s.clear();
  map.changeable(0.5, 100.0, s);
  EXPECT_FALSE(covered(s, 85, 50));
  EXPECT_TRUE(covered(s, 0, 50));
}

}  // namespace
}  // namespace swiftlet::sim
