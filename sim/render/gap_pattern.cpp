// SPDX-License-Identifier: Apache-2.0
#include "sim/render/gap_pattern.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

namespace swiftlet::sim {

namespace {

constexpr int kMaxTexels = 4096;

uint8_t dn(double v) { return static_cast<uint8_t>(std::lround(std::clamp(v, 0.0, 255.0))); }

}  // namespace

PatternGrid pattern_grid(double inner_m, double band_m) {
  PatternGrid best;
  double best_err = 1e30;
  for (int n = 1;; ++n) {
    const double texel = band_m / n;
    const double inner_texels = inner_m / texel;
    const int total = 2 * n + static_cast<int>(std::lround(inner_texels));
    if (total > kMaxTexels) break;
    const double err = std::abs(inner_texels - std::round(inner_texels)) * texel;  // misplaced edge, m
    if (err < best_err) {
      best = PatternGrid{total, n};
      best_err = err;
    }
    if (err < 1e-9) break;
  }
  if (best.texels == 0) best = PatternGrid{3, 1};  // a band wider than a 4096th of the pattern cannot miss
  return best;
}

Texture make_gap_pattern_texture(const msg::GapDescription& gap, const GapPatternShades& shades) {
  const Eigen::Vector2d inner = 2.0 * gap.pattern_inner_half_m();
  const PatternGrid gx = pattern_grid(inner.x(), gap.pattern_band_m);
  const PatternGrid gy = pattern_grid(inner.y(), gap.pattern_band_m);
  std::vector<uint8_t> texels(static_cast<size_t>(gx.texels) * static_cast<size_t>(gy.texels));
  for (int j = 0; j < gy.texels; ++j) {
    const bool band_row = j < gy.band_texels || j >= gy.texels - gy.band_texels;
    for (int i = 0; i < gx.texels; ++i) {
      const bool band = band_row || i < gx.band_texels || i >= gx.texels - gx.band_texels;
      texels[static_cast<size_t>(j) * static_cast<size_t>(gx.texels) + static_cast<size_t>(i)] =
          band ? dn(shades.black_dn) : dn(shades.white_dn);
    }
  }
  return Texture(gx.texels, gy.texels, std::move(texels), Texture::Wrap::Fill, Texture::Magnify::Box,
                 static_cast<float>(dn(shades.white_dn)));
}

int add_gap_frame(Scene& scene, const msg::GapDescription& gap, const GapPatternShades& shades) {
  std::string key, what;
  if (!msg::check_gap_description(gap, key, what)) throw std::invalid_argument("gap." + key + ": " + what);
  TexturedPlane frame;
  frame.T_WP.linear() = gap.R_WG();
  frame.T_WP.translation() = gap.center_W;
  frame.size_m = Eigen::Vector2d(gap.width_m, gap.height_m) + Eigen::Vector2d::Constant(2.0 * gap.frame_border_m);
  frame.hole_m = Eigen::Vector2d(gap.width_m, gap.height_m);
  frame.value_dn = static_cast<float>(dn(shades.white_dn));
  frame.texture = scene.add_texture(make_gap_pattern_texture(gap, shades));
  // The tile is the outer quadrangle, centred: its texel rows run along -y_P, symmetric anyway.
  frame.texture_size_m = 2.0 * gap.pattern_outer_half_m();
  return scene.add_plane(frame);
}

}  // namespace swiftlet::sim
