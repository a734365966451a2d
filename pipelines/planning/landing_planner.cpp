// SPDX-License-Identifier: Apache-2.0
#include "pipelines/planning/landing_planner.hpp"

#include <algorithm>

namespace swiftlet::planning {

double LandingPlanner::duration(int k) const {
  const double T = params_.horizon_s * static_cast<double>(k + 1) / static_cast<double>(params_.n_candidates);
  return std::max(T, params_.min_duration_s);
}

void LandingPlanner::evaluate(const AxisState3& from, const TargetState& aim, double T, int k,
                              std::optional<LandingCandidate>& best, LandingPlanStats& st) const {
  AxisState3 to;
  to.p = aim.p;
  to.v = aim.v;
  to.a = aim.a;
  const MinJerkPrimitive prim(from, to, T);
  const double cost = prim.jerk_cost();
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
  ++st.feasible;
  best = LandingCandidate{prim, k, cost, aim.p};
}

}  // namespace swiftlet::planning
