// SPDX-License-Identifier: Apache-2.0
// The gap's frame as the camera sees it (A.3.1, Fig. A.1): one plane at T_WG (centre_W, R_WG())
// with the opening as its hole, textured with the detection pattern of msg::GapDescription — white,
// with a black band whose outer and inner edges are the pattern's two quadrangles.
//
// Crisp, exact edges: the texture spans the outer quadrangle only (white beyond it: Wrap::Fill)
// and its texels are uniform boxes (Magnify::Box, as the pad's tag cells), sized per axis so that
// both edges of the band fall on texel boundaries. The renderer then anti-aliases the band's edges
// over one pixel exactly where the metric pattern has them (for the default pattern: 2 cm texels,
// 54 x 28; any geometry given in whole millimetres is exact up to a 4 m wide pattern, others are
// placed on the nearest texel boundary of the finest grid that fits).
#pragma once
#include <Eigen/Core>

#include "core/msg/gap_description.hpp"
#include "sim/render/scene.hpp"
#include "sim/render/texture.hpp"

namespace swiftlet::sim {

struct GapPatternShades {
  double white_dn = 220.0;
  double black_dn = 25.0;
};

// Texels of the pattern along one axis: `band_texels` black at either end of `texels`.
struct PatternGrid {
  int texels = 0;
  int band_texels = 0;
};
// The grid for an axis whose inner quadrangle is inner_m wide and band band_m: the coarsest whose
// texel divides both (within 1 nm), else the finest-error one within 4096 texels.
PatternGrid pattern_grid(double inner_m, double band_m);

Texture make_gap_pattern_texture(const msg::GapDescription& gap, const GapPatternShades& shades = {});

// Adds the frame and returns its plane index. Throws std::invalid_argument on a pattern that does
// not fit the frame (msg::check_gap_description).
int add_gap_frame(Scene& scene, const msg::GapDescription& gap, const GapPatternShades& shades = {});

}  // namespace swiftlet::sim
