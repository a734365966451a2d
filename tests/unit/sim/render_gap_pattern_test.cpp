// SPDX-License-Identifier: Apache-2.0
// The gap frame's pattern texture: its texel grid puts both edges of the black band exactly on
// the metric edges of msg::GapDescription's quadrangles, the frame has the opening as its hole,
// and a pattern that does not fit the frame is refused.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "sim/render/gap_pattern.hpp"

namespace swiftlet::sim {
namespace {

// Texel i of an axis of `texels` over [-half, half]: its left edge in metres.
double edge_m(int i, int texels, double half) { return -half + 2.0 * half * i / texels; }

void expect_band_on_edges(const msg::GapDescription& g) {
  const Texture t = make_gap_pattern_texture(g);
  const Eigen::Vector2d outer = g.pattern_outer_half_m(), inner = g.pattern_inner_half_m();
  const double black = t.texel(0, 0);
  // Along x (row through the middle) and y (column through the middle): black exactly from the
  // outer edge to the inner edge.
  const int jm = t.height() / 2, im = t.width() / 2;
  for (int i = 0; i < t.width(); ++i) {
    const double x0 = edge_m(i, t.width(), outer.x()), x1 = edge_m(i + 1, t.width(), outer.x());
    const bool band = x1 <= -inner.x() + 1e-9 || x0 >= inner.x() - 1e-9;
    EXPECT_EQ(t.texel(i, jm) == black, band) << "x texel " << i;
    // No texel straddles an inner edge.
    EXPECT_FALSE(x0 < -inner.x() - 1e-9 && x1 > -inner.x() + 1e-9) << "x texel " << i;
    EXPECT_FALSE(x0 < inner.x() - 1e-9 && x1 > inner.x() + 1e-9) << "x texel " << i;
  }
  for (int j = 0; j < t.height(); ++j) {
    const double y0 = edge_m(j, t.height(), outer.y()), y1 = edge_m(j + 1, t.height(), outer.y());
    const bool band = y1 <= -inner.y() + 1e-9 || y0 >= inner.y() - 1e-9;
    EXPECT_EQ(t.texel(im, j) == black, band) << "y texel " << j;
  }
  EXPECT_NEAR(t.texel(im, jm), 220.0, 0.5);
  EXPECT_NEAR(black, 25.0, 0.5);
  EXPECT_NEAR(t.fill_dn(), 220.0, 0.5);  // white beyond the outer quadrangle
}

TEST(GapPattern, BandEdgesLandOnTexelBoundaries) {
  const msg::GapDescription g;
  const Texture t = make_gap_pattern_texture(g);
  EXPECT_EQ(t.width(), 54);  // 2 cm texels over 1.08 m
  EXPECT_EQ(t.height(), 28);
  expect_band_on_edges(g);
  msg::GapDescription odd;
  odd.width_m = 0.737;
  odd.height_m = 0.291;
  odd.pattern_margin_m = 0.013;
  odd.pattern_band_m = 0.087;
  expect_band_on_edges(odd);
}

TEST(GapPattern, FrameWithTheOpeningAsItsHole) {
  msg::GapDescription g;
  g.roll_deg = 30.0;
  Scene scene;
  const int idx = add_gap_frame(scene, g);
  const TexturedPlane& p = scene.planes[static_cast<size_t>(idx)];
  EXPECT_TRUE(p.hole_m.isApprox(Eigen::Vector2d(0.80, 0.28)));
  EXPECT_TRUE(p.size_m.isApprox(Eigen::Vector2d(1.40, 0.88)));
  EXPECT_TRUE(p.texture_size_m.isApprox(Eigen::Vector2d(1.08, 0.56)));
  EXPECT_TRUE(p.T_WP.linear().isApprox(g.R_WG()));
  EXPECT_TRUE(p.T_WP.translation().isApprox(g.center_W));
  msg::GapDescription bad;
  bad.pattern_band_m = 0.27;
  EXPECT_THROW(add_gap_frame(scene, bad), std::invalid_argument);
}

}  // namespace
}  // namespace swiftlet::sim
