// SPDX-License-Identifier: Apache-2.0
#include "sim/render/surfaces.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "sim/render/pixel_noise.hpp"

namespace swiftlet::sim {

namespace {

// Lattice value in [-1, 1] of octave o at (i, j), periodic in `period` cells.
double lattice(uint64_t seed, int o, int i, int j, int period) {
  const auto wi = static_cast<uint64_t>((i % period + period) % period);
  const auto wj = static_cast<uint64_t>((j % period + period) % period);
  const uint64_t h = mix64(seed ^ mix64((static_cast<uint64_t>(o) << 48) ^ (wj << 24) ^ wi));
  return static_cast<double>(h >> 11) * (2.0 / 9007199254740992.0) - 1.0;
}

double smooth(double x) { return x * x * (3.0 - 2.0 * x); }

}  // namespace

Texture make_value_noise_texture(int size, int finest_cell_texels, int octaves, double persistence,
                                 double mean_dn, double contrast_dn, uint64_t seed) {
  if (size < 2 || !std::has_single_bit(static_cast<unsigned>(size)) || finest_cell_texels < 1 ||
      size % finest_cell_texels != 0) {
    throw std::invalid_argument("noise texture: size must be a power of two divisible by the cell size");
  }
  std::vector<double> acc(static_cast<size_t>(size) * static_cast<size_t>(size), 0.0);
  double total = 0.0;
  for (int o = 0, cell = finest_cell_texels; o < octaves && cell <= size; ++o, cell *= 2) {
    const int period = size / cell;
    // Coarse octaves carry the large-scale variation: the finest has the least amplitude.
    const double amp = std::pow(persistence, octaves - 1 - o);
    total += amp;
    for (int y = 0; y < size; ++y) {
      const double gy = (y + 0.5) / cell;
      const int j = static_cast<int>(std::floor(gy));
      const double fy = smooth(gy - j);
      for (int x = 0; x < size; ++x) {
        const double gx = (x + 0.5) / cell;
        const int i = static_cast<int>(std::floor(gx));
        const double fx = smooth(gx - i);
        const double v00 = lattice(seed, o, i, j, period), v10 = lattice(seed, o, i + 1, j, period);
        const double v01 = lattice(seed, o, i, j + 1, period), v11 = lattice(seed, o, i + 1, j + 1, period);
        const double top = v00 + fx * (v10 - v00), bottom = v01 + fx * (v11 - v01);
        acc[static_cast<size_t>(y) * static_cast<size_t>(size) + static_cast<size_t>(x)] +=
            amp * (top + fy * (bottom - top));
      }
    }
  }
  std::vector<uint8_t> texels(acc.size());
  // Sums of independent octaves concentrate around 0; 2x the normalised sum spreads them back out.
  const double k = total > 0.0 ? 2.0 * contrast_dn / total : 0.0;
  for (size_t n = 0; n < acc.size(); ++n) {
    texels[n] = static_cast<uint8_t>(std::lround(std::clamp(mean_dn + k * acc[n], 0.0, 255.0)));
  }
  return Texture(size, size, std::move(texels), Texture::Wrap::Repeat, Texture::Magnify::Bilinear);
}

Texture make_checker_texture(double dark_dn, double light_dn) {
  const auto d = static_cast<uint8_t>(std::lround(std::clamp(dark_dn, 0.0, 255.0)));
  const auto l = static_cast<uint8_t>(std::lround(std::clamp(light_dn, 0.0, 255.0)));
  return Texture(2, 2, {d, l, l, d}, Texture::Wrap::Repeat, Texture::Magnify::Box);
}

int add_ground(Scene& scene, const GroundParams& params) {
  const int tex = scene.add_texture(make_value_noise_texture(params.texels, 4, 7, 0.6, params.mean_dn,
                                                             params.contrast_dn, static_cast<uint64_t>(params.seed)));
  TexturedPlane ground;
  ground.size_m = Eigen::Vector2d::Constant(params.size_m);
  ground.texture = tex;
  ground.texture_size_m = Eigen::Vector2d::Constant(params.tile_m);
  return scene.add_plane(ground);
}

int add_walls(Scene& scene, const Eigen::Vector2d& min_xy, const Eigen::Vector2d& max_xy, double height_m,
              double tile_m, uint64_t seed) {
  const int tex = scene.add_texture(make_value_noise_texture(256, 4, 6, 0.6, 140.0, 60.0, seed));
  const Eigen::Vector2d mid = 0.5 * (min_xy + max_xy), ext = max_xy - min_xy;
  int first = -1;
  // (wall centre, inward normal, length) of the +x, +y, -x, -y walls.
  const struct {
    Eigen::Vector2d c, n;
    double len;
  } walls[4] = {{{max_xy.x(), mid.y()}, {-1.0, 0.0}, ext.y()},
                {{mid.x(), max_xy.y()}, {0.0, -1.0}, ext.x()},
                {{min_xy.x(), mid.y()}, {1.0, 0.0}, ext.y()},
                {{mid.x(), min_xy.y()}, {0.0, 1.0}, ext.x()}};
  for (const auto& w : walls) {
    TexturedPlane p;
    const Eigen::Vector3d z_P(w.n.x(), w.n.y(), 0.0), y_P = Eigen::Vector3d::UnitZ();
    p.T_WP.linear().col(0) = y_P.cross(z_P);
    p.T_WP.linear().col(1) = y_P;
    p.T_WP.linear().col(2) = z_P;
    p.T_WP.translation() = Eigen::Vector3d(w.c.x(), w.c.y(), 0.5 * height_m);
    p.size_m = Eigen::Vector2d(w.len, height_m);
    p.texture = tex;
    p.texture_size_m = Eigen::Vector2d::Constant(tile_m);
    const int idx = scene.add_plane(p);
    if (first < 0) first = idx;
  }
  return first;
}

}  // namespace swiftlet::sim
