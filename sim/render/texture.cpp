// SPDX-License-Identifier: Apache-2.0
#include "sim/render/texture.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace swiftlet::sim {

Texture::Texture(int width, int height, std::vector<uint8_t> texels, Wrap wrap, Magnify magnify, float fill_dn)
    : wrap_(wrap), magnify_(magnify), fill_(fill_dn) {
  if (width < 1 || height < 1 || texels.size() != static_cast<size_t>(width) * static_cast<size_t>(height)) {
    throw std::invalid_argument("texture: " + std::to_string(width) + "x" + std::to_string(height) + " with " +
                                std::to_string(texels.size()) + " texels");
  }
  if (wrap == Wrap::Repeat && (!std::has_single_bit(static_cast<unsigned>(width)) ||
                               !std::has_single_bit(static_cast<unsigned>(height)))) {
    throw std::invalid_argument("texture: a repeating texture needs power-of-two sizes, got " +
                                std::to_string(width) + "x" + std::to_string(height));
  }
  levels_.push_back(Level{width, height, 1.0f, std::move(texels)});
  // Each coarser texel is the mean of the 2x2 finer ones; beyond the border they are the fill
  // (Wrap::Fill) or the wrapped texels, so every level covers the same area and the coordinate
  // scale is exactly 2^-l even for odd sizes.
  while (levels_.back().w > 1 || levels_.back().h > 1) {
    const Level& f = levels_.back();
    Level c;
    c.w = (f.w + 1) / 2;
    c.h = (f.h + 1) / 2;
    c.scale = 0.5f * f.scale;
    c.v.resize(static_cast<size_t>(c.w) * static_cast<size_t>(c.h));
    for (int j = 0; j < c.h; ++j) {
      for (int i = 0; i < c.w; ++i) {
        const float sum = fetch(f, 2 * i, 2 * j) + fetch(f, 2 * i + 1, 2 * j) + fetch(f, 2 * i, 2 * j + 1) +
                          fetch(f, 2 * i + 1, 2 * j + 1);
        c.v[static_cast<size_t>(j) * static_cast<size_t>(c.w) + static_cast<size_t>(i)] =
            static_cast<uint8_t>(std::lround(0.25f * sum));
      }
    }
    levels_.push_back(std::move(c));
  }
}

}  // namespace swiftlet::sim
