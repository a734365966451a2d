// SPDX-License-Identifier: Apache-2.0
// Automatic morphology selection for a gap (ours: the thesis sets the morphology by hand, E.4.4):
// given the gap's opening (width along x_G, height along y_G), its orientation and the attitude
// the vehicle passes it with (level, heading given), the morphology that fits the opening with at
// least margin_m on every side and is the smallest change from the current arm angles (max over
// arms of |Δθ|): the current one if it fits, else the nearest of X, T, H, O. The fit projects the
// vehicle's extents (propeller disks, body: vehicle_extents.hpp) onto the gap plane. Pure.
#pragma once
#include <array>
#include <string>

#include <Eigen/Core>

#include "core/msg/vehicle.hpp"

namespace swiftlet::control {

struct MorphologySelectionParams {
  double margin_m = 0.02;  // clearance required on every side of the opening

  template <class V> void visit(V& v) {
    v.num("margin_m", margin_m, 0.0, 1.0, "clearance the chosen morphology must leave on every side of the gap, m");
  }
};

struct GapOpening {
  double width_m = 0.0, height_m = 0.0;          // along x_G, y_G
  Eigen::Matrix3d R_WG = Eigen::Matrix3d::Identity();
};

struct MorphologyChoice {
  bool found = false;
  std::string name;                  // "current", or the thesis name
  std::array<double, 4> theta_rad{};
  double clearance_m = 0.0;          // smallest distance of the extents to the opening's edge
};

// Clearance of the vehicle in `theta_rad` passing the opening with attitude R_WB (negative: it
// does not fit).
double gap_clearance_m(const msg::VehicleDescription& v, const std::array<double, 4>& theta_rad, const GapOpening& gap,
                       const Eigen::Matrix3d& R_WB);

MorphologyChoice select_morphology(const msg::VehicleDescription& v, const std::array<double, 4>& current_rad,
                                   const GapOpening& gap, const Eigen::Matrix3d& R_WB,
                                   const MorphologySelectionParams& params);

}  // namespace swiftlet::control
