// SPDX-License-Identifier: Apache-2.0
// AprilTag textures drawn from libapriltag's family code bits (classic square families: tag36h11,
// tag36h10, tag25h9, tag16h5), and the 150x150 cm landing pad of Appendix F (F.3.4) carrying one.
//
// Cells: a tag of family XhY is total_cells wide: a one-cell white border, the black border
// square (border_cells wide, the tag's metric "size" as AprilTag and PnP use it) and the data
// cells, white where the code bit is 1 (the layout of libapriltag's apriltag_to_image).
//
// The pad (tag36h11 id 0 by default): the tag's black square is 1.2 m, so the tag with its white
// border (1.5 m) fills the pad exactly and the pad's edge is the white border. The whole tag is
// in a 752x480, f = 376 px down-looking view only above about 1.1 m; for the last part of the
// descent a second tag is nested in the centre 2x2 data cells (a 0.3 m tag, black square 0.24 m,
// whole in view down to about 0.25 m). Its id and rotation are chosen so that the four cell
// centres where the detector samples those outer data bits show exactly the outer tag's bits (a
// corner data cell of the inner tag sits on each), so the outer tag still decodes without a bit
// error; among the matches, the one whose sampled cells agree most with their neighbours (robust
// to blur at range); for the default tag36h11 id 0 that is id 582, turned by 180°. Needs a 10-cell
// family (tag36h11, tag36h10): the sample points then fall on inner cell centres. Both tags are
// centred on the pad, so either gives the pad's centre.
#pragma once
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "sim/render/scene.hpp"
#include "sim/render/texture.hpp"

namespace swiftlet::sim {

struct TagLayout {
  int total_cells = 0;   // with the white border
  int border_cells = 0;  // the black border square
  int codes = 0;         // ids in the family
};
// Throws std::invalid_argument for families other than the classic square ones.
TagLayout tag_layout(const std::string& family);

// total_cells^2 cells, row-major, row 0 at the top of the tag, true = white.
std::vector<bool> tag_cells(const std::string& family, int id);

// One texel per cell (Box magnification, so the edges stay crisp at any range); outside the tag
// the texture is white (Wrap::Fill). Map it onto total_cells / border_cells * size_m metres.
Texture make_tag_texture(const std::string& family, int id, double black_dn = 25.0, double white_dn = 230.0);

struct LandingPadParams {
  double size_m = 1.5;   // square pad (F.3.4)
  std::string family = "tag36h11";
  int tag_id = 0;
  double tag_size_m = 1.2;  // black border square of the outer tag
  bool nested = true;       // a small tag in the centre for the close range
  double black_dn = 25.0;
  double white_dn = 230.0;

  template <class V> void visit(V& v) {
    v.num("size_m", size_m, 0.1, 10.0, "landing pad side, m");
    v.text("family", family, "AprilTag family of the pad's tag (tag36h11, tag36h10, tag25h9, tag16h5)");
    v.num("tag_id", tag_id, 0, 100000, "id of the outer tag");
    v.num("tag_size_m", tag_size_m, 0.01, 10.0, "black border square of the outer tag, m");
    v.flag("nested", nested, "nest a small tag in the centre for close range (10-cell families)");
    v.num("black_dn", black_dn, 0.0, 255.0, "radiance of black cells, DN");
    v.num("white_dn", white_dn, 0.0, 255.0, "radiance of the white pad and cells, DN");
  }
};

struct PadTag {
  int id = -1;           // -1: none
  double size_m = 0.0;   // black border square
  int rotation = 0;      // quarter turns (counter-clockwise seen from above) relative to the pad
};

struct LandingPad {
  int plane = -1;  // index in Scene::planes: move the pad with its T_WP
  PadTag outer, inner;
};

// The pad's frame P: origin at the centre of its top face, z_P up; the tags are centred on it and
// read upright seen from above with their top edge towards +y_P. Throws std::invalid_argument on a
// bad family or id, a tag larger than the pad, or nesting in a family that cannot nest.
LandingPad add_landing_pad(Scene& scene, const LandingPadParams& params,
                           const Eigen::Isometry3d& T_WP = Eigen::Isometry3d::Identity());

}  // namespace swiftlet::sim
