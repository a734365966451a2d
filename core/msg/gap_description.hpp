// SPDX-License-Identifier: Apache-2.0
// The gap of Appendix A as the world has it (config `gap.*`): a rectangular opening, width along
// the gap's x (long side) and height along its y (short side), in the plane z_G = 0 of frame G.
// The sim builds the frame and checks collisions from it; in oracle mode the mission knows it.
#pragma once
#include <numbers>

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

  template <class V> void visit(V& v) {
    v.num("center_W", center_W, -1e3, 1e3, "gap centre in W, m");
    v.num("roll_deg", roll_deg, -90.0, 90.0, "gap roll about world x, deg");
    v.num("pitch_deg", pitch_deg, -90.0, 90.0, "gap pitch about world y, deg");
    v.num("width_m", width_m, 0.05, 10.0, "opening width (long side), m");
    v.num("height_m", height_m, 0.05, 10.0, "opening height (short side), m");
    v.num("frame_border_m", frame_border_m, 0.0, 10.0, "frame border around the opening, m");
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

}  // namespace swiftlet::msg
