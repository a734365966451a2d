// SPDX-License-Identifier: Apache-2.0
// Procedural surfaces for camera worlds: the textured ground (so that down- and forward-looking
// images are never empty) and optional walls around the mission area. Textures are baked once at
// start-up into tiling textures and then filtered like any other (texture.hpp).
#pragma once
#include <cstdint>

#include <Eigen/Core>

#include "sim/render/scene.hpp"
#include "sim/render/texture.hpp"

namespace swiftlet::sim {

// Tiling fractal value noise: octaves of smoothly interpolated random lattices whose periods
// divide the texture, so the tile repeats seamlessly. size: power of two; finest lattice cell
// `finest_cell_texels` texels, each coarser octave twice the cell and `persistence` the amplitude.
Texture make_value_noise_texture(int size, int finest_cell_texels, int octaves, double persistence,
                                 double mean_dn, double contrast_dn, uint64_t seed);
// A repeating checkerboard of 2x2 uniform texels (Box magnification: crisp, anti-aliased edges);
// one texel per square, so a plane tile of 2 squares per side.
Texture make_checker_texture(double dark_dn, double light_dn);

struct GroundParams {
  double size_m = 400.0;        // square, centred on the origin of W
  double tile_m = 8.0;          // metric size of one noise tile
  int texels = 512;             // per tile side (power of two)
  double mean_dn = 110.0;
  double contrast_dn = 55.0;    // amplitude of the noise around the mean
  int seed = 7;

  template <class V> void visit(V& v) {
    v.num("size_m", size_m, 1.0, 1e5, "ground plane side, m");
    v.num("tile_m", tile_m, 0.1, 1e3, "ground texture tile, m");
    v.num("texels", texels, 16, 4096, "ground texture texels per tile side (power of two)");
    v.num("mean_dn", mean_dn, 0.0, 255.0, "mean ground brightness, DN");
    v.num("contrast_dn", contrast_dn, 0.0, 127.0, "ground texture amplitude, DN");
    v.num("seed", seed, 0, 1 << 30, "ground texture pattern");
  }
};

// Adds the ground (z_W = 0, texture upright seen from above) and returns its plane index.
int add_ground(Scene& scene, const GroundParams& params);

// Four vertical walls on the border of the box [min_xy, max_xy], from z = 0 to height_m, facing
// inwards, textured with tiling noise of tile_m. Returns the index of the first (+x) wall.
int add_walls(Scene& scene, const Eigen::Vector2d& min_xy, const Eigen::Vector2d& max_xy, double height_m,
              double tile_m = 4.0, uint64_t seed = 11);

}  // namespace swiftlet::sim
