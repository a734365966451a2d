// SPDX-License-Identifier: Apache-2.0
#include "pipelines/control/morphology_selection.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "pipelines/control/morphologies.hpp"
#include "pipelines/control/vehicle_extents.hpp"

namespace swiftlet::control {

double gap_clearance_m(const msg::VehicleDescription& v, const std::array<double, 4>& theta_rad, const GapOpening& gap,
                       const Eigen::Matrix3d& R_WB) {
  const Eigen::Matrix3d R_GB = gap.R_WG.transpose() * R_WB;
  double clearance = std::numeric_limits<double>::infinity();
  for (const Eigen::Vector3d& p_B : vehicle_extent_points_B(v, theta_rad)) {
    const Eigen::Vector3d p_G = R_GB * p_B;
    clearance = std::min({clearance, 0.5 * gap.width_m - std::abs(p_G.x()), 0.5 * gap.height_m - std::abs(p_G.y())});
  }
  return clearance;
}

MorphologyChoice select_morphology(const msg::VehicleDescription& v, const std::array<double, 4>& current_rad,
                                   const GapOpening& gap, const Eigen::Matrix3d& R_WB,
                                   const MorphologySelectionParams& params) {
  struct Candidate {
    std::string name;
    std::array<double, 4> theta;
    double change;
  };
  std::vector<Candidate> candidates{{"current", current_rad, 0.0}};
  for (const NamedMorphology& m : thesis_morphologies()) {
    double change = 0.0;
    for (size_t i = 0; i < 4; ++i) change = std::max(change, std::abs(m.theta_rad[i] - current_rad[i]));
    candidates.push_back({m.name, m.theta_rad, change});
  }
  std::stable_sort(candidates.begin(), candidates.end(),
                   [](const Candidate& a, const Candidate& b) { return a.change < b.change; });
  MorphologyChoice best;
  for (const Candidate& c : candidates) {
    const double clearance = gap_clearance_m(v, c.theta, gap, R_WB);
    if (clearance >= params.margin_m) return {true, c.name, c.theta, clearance};
    if (!best.found && (best.name.empty() || clearance > best.clearance_m)) best = {false, c.name, c.theta, clearance};
  }
  return best;  // none fits: the one that comes closest, found = false
}

}  // namespace swiftlet::control
