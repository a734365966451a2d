// SPDX-License-Identifier: Apache-2.0
// Texture filtering: box magnification is the exact area average over the footprint, the mip
// levels are box averages (odd sizes included), repeat wraps, fill surrounds; and in a render a
// pattern far finer than a pixel comes out as its mean instead of aliasing.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "render_test_scenes.hpp"

namespace swiftlet::sim {
namespace {

TEST(RenderTexture, BoxFilterIsTheAreaAverageOverTheFootprint) {
  // Texels 0, 100 / 200, 40 (row 0 on top).
  const Texture t(2, 2, {0, 100, 200, 40}, Texture::Wrap::Fill, Texture::Magnify::Box, 255.0f);
  EXPECT_FLOAT_EQ(t.sample(0.5f, 0.5f, 0.1f, 0.1f), 0.0f);      // inside texel (0, 0)
  EXPECT_FLOAT_EQ(t.sample(1.0f, 0.5f, 1.0f, 0.2f), 50.0f);     // straddles (0, 0) and (1, 0) half-half
  EXPECT_FLOAT_EQ(t.sample(1.25f, 0.5f, 1.0f, 0.2f), 75.0f);    // a quarter on (0, 0)
  EXPECT_FLOAT_EQ(t.sample(1.0f, 1.0f, 1.0f, 1.0f), 85.0f);     // all four
  EXPECT_FLOAT_EQ(t.sample(-0.5f, 0.5f, 0.1f, 0.1f), 255.0f);   // outside: the fill
  EXPECT_FLOAT_EQ(t.sample(0.0f, 0.5f, 1.0f, 0.1f), 127.5f);    // half fill, half texel (0, 0)
  // A footprint of 2 texels takes mip level 1: the mean of the 2x2 block.
  EXPECT_NEAR(t.sample(1.0f, 1.0f, 2.0f, 2.0f), 85.0f, 0.5f);
}

TEST(RenderTexture, MipLevelsAverageAndRepeatWraps) {
  // 3x1 texels 30, 60, 90 with fill 0: a level-1 texel averages a 2x2 block, the fill included
  // beyond the border (so level 1 covers exactly the area of level 0): (30 + 60 + 0 + 0) / 4.
  const Texture odd(3, 1, {30, 60, 90}, Texture::Wrap::Fill, Texture::Magnify::Box, 0.0f);
  EXPECT_EQ(odd.levels(), 3);
  EXPECT_NEAR(odd.sample(1.0f, 1.0f, 2.0f, 2.0f), 22.5f, 0.5f);
  EXPECT_NEAR(odd.sample(3.0f, 1.0f, 2.0f, 2.0f), 22.5f, 0.5f);  // (90 + 0 + 0 + 0) / 4
  const Texture rep(4, 4, std::vector<uint8_t>(16, 10), Texture::Wrap::Repeat, Texture::Magnify::Bilinear);
  EXPECT_FLOAT_EQ(rep.sample(-7.3f, 130.2f, 0.5f, 0.5f), 10.0f);
  std::vector<uint8_t> ramp(4);
  for (int i = 0; i < 4; ++i) ramp[static_cast<size_t>(i)] = static_cast<uint8_t>(40 * i);
  const Texture wrap(4, 1, ramp, Texture::Wrap::Repeat, Texture::Magnify::Bilinear);
  EXPECT_FLOAT_EQ(wrap.sample(4.0f, 0.5f, 0.5f, 0.5f), 60.0f);  // between texel 3 (120) and texel 0 (0)
  EXPECT_FLOAT_EQ(wrap.sample(8.5f, 0.5f, 0.5f, 0.5f), 0.0f);   // texel 0 two periods on
  EXPECT_THROW(Texture(3, 4, std::vector<uint8_t>(12, 0), Texture::Wrap::Repeat, Texture::Magnify::Box),
               std::invalid_argument);
  EXPECT_THROW(Texture(2, 2, std::vector<uint8_t>(3, 0), Texture::Wrap::Fill, Texture::Magnify::Box), std::invalid_argument);
}

TEST(RenderTexture, FinePatternFarAwayRendersAsItsMean) {
  // A 1 cm checkerboard of 30 / 230 DN seen from 8 m: about 20 squares per pixel.
  Scene scene;
  const int tex = scene.add_texture(make_checker_texture(30.0, 230.0));
  TexturedPlane pl;
  pl.size_m = Eigen::Vector2d(100.0, 100.0);
  pl.texture = tex;
  pl.texture_size_m = Eigen::Vector2d(0.02, 0.02);
  scene.add_plane(pl);
  const msg::CameraDescription cam = render_test::down_camera();
  RenderParams rp;
  rp.noise_sigma_dn = 0.0;
  CameraRenderer r(cam, rp, 0);
  for (double h : {0.3, 8.0}) {
    const GrayImage& im =
        r.render(scene, CameraRenderer::T_WC(render_test::body_pose(Eigen::Vector3d(0.0, 0.0, h), 0.3), cam), 0);
    int off = 0;
    for (uint8_t v : im.data) off += std::abs(static_cast<int>(v) - 130) > 3;
    if (h > 1.0) {
      EXPECT_EQ(off, 0) << "aliasing at " << h << " m";
    } else {
      EXPECT_GT(off, static_cast<int>(im.data.size()) / 2) << "the squares are resolved at " << h << " m";
    }
  }
}

}  // namespace
}  // namespace swiftlet::sim
