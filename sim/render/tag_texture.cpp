// SPDX-License-Identifier: Apache-2.0
#include "sim/render/tag_texture.hpp"

#include <apriltag/apriltag.h>
#include <apriltag/tag16h5.h>
#include <apriltag/tag25h9.h>
#include <apriltag/tag36h10.h>
#include <apriltag/tag36h11.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <memory>
#include <stdexcept>

namespace swiftlet::sim {

namespace {

struct FamilyDeleter {
  void (*destroy)(apriltag_family_t*);
  void operator()(apriltag_family_t* f) const { destroy(f); }
};
using FamilyPtr = std::unique_ptr<apriltag_family_t, FamilyDeleter>;

FamilyPtr open_family(const std::string& name) {
  if (name == "tag36h11") return FamilyPtr(tag36h11_create(), FamilyDeleter{&tag36h11_destroy});
  if (name == "tag36h10") return FamilyPtr(tag36h10_create(), FamilyDeleter{&tag36h10_destroy});
  if (name == "tag25h9") return FamilyPtr(tag25h9_create(), FamilyDeleter{&tag25h9_destroy});
  if (name == "tag16h5") return FamilyPtr(tag16h5_create(), FamilyDeleter{&tag16h5_destroy});
  throw std::invalid_argument("apriltag family '" + name + "': expected one of tag36h11, tag36h10, tag25h9, tag16h5");
}

std::vector<bool> cells_of(const apriltag_family_t& f, int id) {
  if (id < 0 || id >= static_cast<int>(f.ncodes)) {
    throw std::invalid_argument(std::string("apriltag ") + f.name + ": id " + std::to_string(id) + " out of 0.." +
                                std::to_string(f.ncodes - 1));
  }
  const int n = f.total_width;
  std::vector<bool> cells(static_cast<size_t>(n * n));
  for (int y = 0; y < n; ++y) {
    for (int x = 0; x < n; ++x) {
      const int ring = (n - 1 - std::max(std::abs(2 * x - (n - 1)), std::abs(2 * y - (n - 1)))) / 2;
      cells[static_cast<size_t>(y * n + x)] = ring == 0;  // white border; the black square and data start black
    }
  }
  const int offset = (n - f.width_at_border) / 2;
  const uint64_t code = f.codes[id];
  for (uint32_t i = 0; i < f.nbits; ++i) {
    if ((code >> (f.nbits - 1 - i)) & 1u) {
      const auto x = static_cast<int>(f.bit_x[i]) + offset, y = static_cast<int>(f.bit_y[i]) + offset;
      cells[static_cast<size_t>(y * n + x)] = true;
    }
  }
  return cells;
}

uint8_t dn(double v) { return static_cast<uint8_t>(std::lround(std::clamp(v, 0.0, 255.0))); }

// Cell (x, y) of a grid of n after `quarter_turns` counter-clockwise rotations (seen as an image
// with y down, a counter-clockwise turn maps (x, y) to (y, n-1-x)).
bool rotated_cell(const std::vector<bool>& cells, int n, int quarter_turns, int x, int y) {
  for (int r = 0; r < quarter_turns; ++r) {
    const int sx = n - 1 - y, sy = x;  // the cell that moved to (x, y)
    x = sx;
    y = sy;
  }
  return cells[static_cast<size_t>(y * n + x)];
}

}  // namespace

TagLayout tag_layout(const std::string& family) {
  const FamilyPtr f = open_family(family);
  return TagLayout{f->total_width, f->width_at_border, static_cast<int>(f->ncodes)};
}

std::vector<bool> tag_cells(const std::string& family, int id) { return cells_of(*open_family(family), id); }

Texture make_tag_texture(const std::string& family, int id, double black_dn, double white_dn) {
  const std::vector<bool> cells = tag_cells(family, id);
  const int n = static_cast<int>(std::lround(std::sqrt(static_cast<double>(cells.size()))));
  std::vector<uint8_t> texels(cells.size());
  for (size_t i = 0; i < cells.size(); ++i) texels[i] = cells[i] ? dn(white_dn) : dn(black_dn);
  return Texture(n, n, std::move(texels), Texture::Wrap::Fill, Texture::Magnify::Box, static_cast<float>(dn(white_dn)));
}

LandingPad add_landing_pad(Scene& scene, const LandingPadParams& params, const Eigen::Isometry3d& T_WP) {
  const TagLayout layout = tag_layout(params.family);
  const int n = layout.total_cells;
  const double tag_total_m = params.tag_size_m * n / layout.border_cells;
  if (tag_total_m > params.size_m + 1e-9) {
    throw std::invalid_argument("landing_pad.tag_size_m: the tag with its white border (" + std::to_string(tag_total_m) +
                                " m) does not fit the pad (" + std::to_string(params.size_m) + " m)");
  }
  const FamilyPtr family = open_family(params.family);
  const std::vector<bool> outer = cells_of(*family, params.tag_id);
  LandingPad pad;
  pad.outer = PadTag{params.tag_id, params.tag_size_m, 0};
  int scale = 1;  // texels per outer cell
  std::vector<bool> texels = outer;
  if (params.nested) {
    if (n % 4 != 2) {
      throw std::invalid_argument("landing_pad.nested: family " + params.family +
                                  " cannot nest (needs a 10-cell family such as tag36h11)");
    }
    // The inner tag spans the centre 2x2 outer cells (c0, c0 + 1): n/2 inner cells per outer
    // cell. The detector samples outer cell centres, which land on inner cells lo and hi.
    const int c0 = n / 2 - 1, lo = n / 4, hi = 3 * n / 4;
    const int sx[4] = {lo, hi, lo, hi}, sy[4] = {lo, lo, hi, hi};
    const int ox[4] = {c0, c0 + 1, c0, c0 + 1}, oy[4] = {c0, c0, c0 + 1, c0 + 1};
    int best_id = -1, best_rot = 0, best_score = -1;
    for (int id = 0; id < layout.codes; ++id) {
      if (id == params.tag_id) continue;
      const std::vector<bool> inner = cells_of(*family, id);
      for (int rot = 0; rot < 4; ++rot) {
        bool match = true;
        int score = 0;
        for (int s = 0; s < 4 && match; ++s) {
          const bool want = outer[static_cast<size_t>(oy[s] * n + ox[s])];
          match = rotated_cell(inner, n, rot, sx[s], sy[s]) == want;
          for (int dy = -1; dy <= 1; ++dy)
            for (int dx = -1; dx <= 1; ++dx) score += rotated_cell(inner, n, rot, sx[s] + dx, sy[s] + dy) == want;
        }
        if (match && score > best_score) {
          best_id = id;
          best_rot = rot;
          best_score = score;
        }
      }
    }
    if (best_id < 0) throw std::invalid_argument("landing_pad.nested: no inner tag matches the outer tag's bits");
    pad.inner = PadTag{best_id, params.tag_size_m * 2.0 / n, best_rot};
    const std::vector<bool> inner = cells_of(*family, best_id);
    scale = n / 2;
    const int m = n * scale;
    texels.assign(static_cast<size_t>(m * m), false);
    for (int y = 0; y < m; ++y) {
      for (int x = 0; x < m; ++x) {
        const int cx = x / scale, cy = y / scale;
        const bool centre = (cx == c0 || cx == c0 + 1) && (cy == c0 || cy == c0 + 1);
        texels[static_cast<size_t>(y * m + x)] =
            centre ? rotated_cell(inner, n, best_rot, x - c0 * scale, y - c0 * scale) : outer[static_cast<size_t>(cy * n + cx)];
      }
    }
  }
  const int m = n * scale;
  std::vector<uint8_t> values(texels.size());
  for (size_t i = 0; i < texels.size(); ++i) values[i] = texels[i] ? dn(params.white_dn) : dn(params.black_dn);
  const int tex = scene.add_texture(Texture(m, m, std::move(values), Texture::Wrap::Fill, Texture::Magnify::Box,
                                            static_cast<float>(dn(params.white_dn))));
  TexturedPlane plane;
  plane.T_WP = T_WP;
  plane.size_m = Eigen::Vector2d::Constant(params.size_m);
  plane.value_dn = static_cast<float>(dn(params.white_dn));
  plane.texture = tex;
  plane.texture_size_m = Eigen::Vector2d::Constant(tag_total_m);
  pad.plane = scene.add_plane(plane);
  return pad;
}

}  // namespace swiftlet::sim
