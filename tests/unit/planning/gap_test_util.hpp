// SPDX-License-Identifier: Apache-2.0
// Gap poses for the gap planner tests: roll about world x, then pitch about world y, applied to
// the upright gap in a wall facing +x (long side along world y, short side vertical).
#pragma once
#include <cmath>

#include <Eigen/Geometry>

#include "pipelines/planning/gap_traverse.hpp"

namespace swiftlet::planning::test {

inline GapPose make_gap(double roll_deg, double pitch_deg, const Eigen::Vector3d& p_G = {0.0, 0.0, 1.5}) {
  Eigen::Matrix3d R0;
  R0.col(0) = Eigen::Vector3d::UnitY();
  R0.col(1) = Eigen::Vector3d::UnitZ();
  R0.col(2) = Eigen::Vector3d::UnitX();
  const double r = roll_deg * M_PI / 180.0, p = pitch_deg * M_PI / 180.0;
  GapPose g;
  g.p_G = p_G;
  g.R_G = (Eigen::AngleAxisd(p, Eigen::Vector3d::UnitY()) * Eigen::AngleAxisd(r, Eigen::Vector3d::UnitX()))
              .toRotationMatrix() *
          R0;
  return g;
}

}  // namespace swiftlet::planning::test
