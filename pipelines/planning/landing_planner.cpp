// SPDX-License-Identifier: Apache-2.0
#include "pipelines/planning/landing_planner.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/msg/gravity.hpp"

namespace swiftlet::planning {

double LandingPlanner::duration(int k, double urgency) const {
  const double H = params_.near_horizon_s + std::clamp(urgency, 0.0, 1.0) * (params_.horizon_s - params_.near_horizon_s);
  const double T = H * static_cast<double>(k + 1) / static_cast<double>(params_.n_candidates);
  return std::max(T, params_.min_duration_s);
}

double max_tilt(const MinJerkPrimitive& prim) {
  constexpr int kIntervals = 64;
  double worst = 0.0;
  for (int i = 0; i <= kIntervals; ++i) {
    const Eigen::Vector3d a = prim.acceleration(prim.duration_s() * i / kIntervals);
    worst = std::max(worst, std::atan2(a.head<2>().norm(), a.z() + kGravity_mps2));
  }
  return worst;
}

void LandingPlanner::evaluate(const AxisState3& from, const TargetState& aim, double T, int k, double time_weight,
                              std::optional<LandingCandidate>& best, std::optional<LandingCandidate>& least_tilt,
                              LandingPlanStats& st) const {
  AxisState3 to;
  to.p = aim.p;
  to.v = aim.v;
  to.a = aim.a;
  const MinJerkPrimitive prim(from, to, T);
  const double cost = prim.jerk_cost() + time_weight * T;
  if (best && cost >= best->cost) return;  // cheaper tests first: only a better one is checked
  if (!check_position_halfspace(prim, Eigen::Vector3d(0.0, 0.0, params_.ground_z_m + params_.ground_margin_m),
                                Eigen::Vector3d::UnitZ())) {
    ++st.rejected_ground;
    return;
  }
  if (check_inputs(prim, params_.limits) != Feasibility::Feasible) {
    ++st.rejected_inputs;
    return;
  }
  const double tilt = max_tilt(prim);
  if (tilt > params_.max_tilt_deg * std::numbers::pi / 180.0) {
    ++st.rejected_tilt;
    if (!best && (!least_tilt || tilt < least_tilt->max_tilt_rad)) {
      least_tilt = LandingCandidate{prim, k, cost, tilt, false, aim.p};
    }
    return;
  }
  ++st.feasible;
  best = LandingCandidate{prim, k, cost, tilt, true, aim.p};
}

}  // namespace swiftlet::planning
