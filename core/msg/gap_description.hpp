// SPDX-License-Identifier: Apache-2.0
// The gap of Appendix A as the world has it (config `gap.*`): a rectangular opening, width along
// the gap's x (long side) and height along its y (short side), in the plane z_G = 0 of frame G.
// The sim builds the frame and checks collisions from it; in oracle mode the mission knows it.
//
// The frame carries the black-and-white pattern the detector finds (A.3.1, Fig. A.1): around the
// opening a white margin, then a black band, then white up to the frame's outer border. The
// band's outer edge is the pattern's outer quadrangle, its inner edge the inner quadrangle; a
// detector knows the gap from their nesting and the ratio of their areas.
#pragma once
#include <array>
#include <numbers>
#include <string>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace swiftlet::msg {

struct GapDescription {
  Eigen::Vector3d center_W = Eigen::Vector3d(4.0, 0.0, 1.5);
  double roll_deg = 30.0;    // rotation of the gap about world x (A.4.2)
  double pitch_deg = 0.0;    // then about world y
  double width_m = 0.80;     // long side, along the gap's x
  double height_m = 0.28;    // short side, along the gap's y
  double frame_border_m = 0.30;  // frame around the opening; beyond it the vehicle passes freely
  // Pattern: white margin between the opening's edge and the black band, and the band's width.
  // In the gap camera (config/vehicles/gap_830g.yaml, f = 168 px) the default 4 cm margin keeps
  // the band's inner edge 2.2 px from the opening's edge (whatever is seen through it) at 3 m, and
  // the 10 cm band is 2.8 px wide at 6 m. Inner quadrangle 0.88 x 0.36 m, outer 1.08 x 0.56 m.
  double pattern_margin_m = 0.04;
  double pattern_band_m = 0.10;

  template <class V> void visit(V& v) {
    v.num("center_W", center_W, -1e3, 1e3, "gap centre in W, m");
    v.num("roll_deg", roll_deg, -90.0, 90.0, "gap roll about world x, deg");
    v.num("pitch_deg", pitch_deg, -90.0, 90.0, "gap pitch about world y, deg");
    v.num("width_m", width_m, 0.05, 10.0, "opening width (long side), m");
    v.num("height_m", height_m, 0.05, 10.0, "opening height (short side), m");
    v.num("frame_border_m", frame_border_m, 0.0, 10.0, "frame border around the opening, m");
    v.num("pattern_margin_m", pattern_margin_m, 0.0, 10.0, "white margin between the opening and the black band, m");
    v.num("pattern_band_m", pattern_band_m, 1e-3, 10.0, "width of the black band of the detection pattern, m");
  }
  template <class R> void valid(R& report) const;

  // Half sizes (along x_G, y_G) of the pattern's inner and outer quadrangles.
  Eigen::Vector2d pattern_inner_half_m() const {
    return 0.5 * Eigen::Vector2d(width_m, height_m) + Eigen::Vector2d::Constant(pattern_margin_m);
  }
  Eigen::Vector2d pattern_outer_half_m() const {
    return pattern_inner_half_m() + Eigen::Vector2d::Constant(pattern_band_m);
  }
  // The pattern's 8 corners in G (z_G = 0): the outer quadrangle's 4, then the inner's 4, both in
  // the order (-x,-y), (+x,-y), (+x,+y), (-x,+y) — counter-clockwise seen from +z_G. Corner k of
  // the outer and corner 4 + k of the inner lie on the same diagonal.
  std::array<Eigen::Vector3d, 8> pattern_corners_G() const {
    std::array<Eigen::Vector3d, 8> c;
    const Eigen::Vector2d half[2] = {pattern_outer_half_m(), pattern_inner_half_m()};
    constexpr double kSign[4][2] = {{-1.0, -1.0}, {1.0, -1.0}, {1.0, 1.0}, {-1.0, 1.0}};
    for (size_t q = 0; q < 2; ++q) {
      for (size_t k = 0; k < 4; ++k) {
        c[4 * q + k] = Eigen::Vector3d(kSign[k][0] * half[q].x(), kSign[k][1] * half[q].y(), 0.0);
      }
    }
    return c;
  }
  // Area of the outer quadrangle over the inner one (1.91 by default): what the nested-quadrangle
  // check compares with, in the undistorted image (exact in a fronto-parallel view).
  double pattern_area_ratio() const {
    const Eigen::Vector2d o = pattern_outer_half_m(), i = pattern_inner_half_m();
    return (o.x() * o.y()) / (i.x() * i.y());
  }

  // Gap axes in W. At zero roll and pitch the long side is horizontal (along W y), the short side
  // vertical (W z) and the normal along W x, so a vehicle flying +x passes it; roll turns the
  // opening about W x (long side tilts), pitch then leans the plane about W y.
  Eigen::Matrix3d R_WG() const {
    constexpr double kDeg = std::numbers::pi / 180.0;
    Eigen::Matrix3d base;
    base.col(0) = Eigen::Vector3d::UnitY();
    base.col(1) = Eigen::Vector3d::UnitZ();
    base.col(2) = Eigen::Vector3d::UnitX();
    return (Eigen::AngleAxisd(pitch_deg * kDeg, Eigen::Vector3d::UnitY()) *
            Eigen::AngleAxisd(roll_deg * kDeg, Eigen::Vector3d::UnitX()))
               .toRotationMatrix() *
           base;
  }
};

// What ranges cannot express: the pattern must fit on the frame, with white beyond the band (the
// outer quadrangle's edge needs a white side). Returns false with the key and what is wrong.
inline bool check_gap_description(const GapDescription& g, std::string& key, std::string& what) {
  if (!(g.pattern_margin_m + g.pattern_band_m < g.frame_border_m)) {
    key = "pattern_band_m";
    what = "pattern_margin_m + pattern_band_m (" + std::to_string(g.pattern_margin_m + g.pattern_band_m) +
           " m) must be less than frame_border_m (" + std::to_string(g.frame_border_m) + " m)";
    return false;
  }
  return true;
}

template <class R>
void GapDescription::valid(R& report) const {
  std::string key, what;
  if (!check_gap_description(*this, key, what)) report(key, what);
}

}  // namespace swiftlet::msg
