// SPDX-License-Identifier: Apache-2.0
// Approach to the gap traverse (thesis A.2.3–A.2.5, A.5.1): min-jerk candidates from sampled start
// positions (a grid box around the hover point) at rest and sampled durations to the traverse
// initial state (p0, v0, a = g_Π); input and ground feasibility; per-sample perception angle θ
// (A.7–A.9) and the cost J = θ_rms/θ̄ + d0/d̄ (A.10); the cheapest feasible candidate wins.
// replan() re-solves from the current state with the remaining time, keeping the old plan when
// nothing is feasible (A.5.1). No allocation after construction.
#pragma once
#include <array>

#include <Eigen/Core>

#include "pipelines/planning/gap_traverse.hpp"
#include "pipelines/planning/input_feasibility.hpp"
#include "pipelines/planning/min_jerk_primitive.hpp"

namespace swiftlet::planning {

inline constexpr int kMaxApproachSamples = 64;

struct ApproachParams {
  // Start grid: n per world axis, spread uniformly over hover ± start_half_extent_m (n = 1: hover).
  Eigen::Vector3d start_half_extent_m = Eigen::Vector3d(1.0, 1.0, 0.5);
  int n_start_x = 20, n_start_y = 20, n_start_z = 10;
  double T_min_s = 1.0, T_max_s = 3.0;
  int n_durations = 10;
  int n_samples = 20;             // θ samples per candidate (endpoints included)
  double theta_bar_rad = 0.5;     // θ̄ of A.10
  double d_bar_m = 3.0;           // d̄ of A.10
  Eigen::Vector3d camera_axis_B = Eigen::Vector3d::UnitX();  // optical axis r3 in B (forward camera)
  double ground_z_m = 0.0;
  double ground_clearance_m = 0.3;
  InputLimits limits;
  int n_replan_durations = 5;       // t_rem, then t_rem (1 ± spread·i/m) alternating
  double replan_spread = 0.1;
  double replan_min_duration_s = 0.05;  // below this the primitive test is unreliable (A.5.1)

  template <class V> void visit(V& v) {
    v.num("start_half_extent_m", start_half_extent_m, 0.0, 20.0, "start grid half size around hover, m");
    v.num("n_start_x", n_start_x, 1, 1000, "start grid points along world x");
    v.num("n_start_y", n_start_y, 1, 1000, "start grid points along world y");
    v.num("n_start_z", n_start_z, 1, 1000, "start grid points along world z");
    v.num("T_min_s", T_min_s, 0.05, 60.0, "shortest approach duration, s");
    v.num("T_max_s", T_max_s, 0.05, 60.0, "longest approach duration, s");
    v.num("n_durations", n_durations, 1, 1000, "sampled approach durations");
    v.num("n_samples", n_samples, 2, kMaxApproachSamples, "samples per candidate for theta_rms (A.10)");
    v.num("theta_bar_rad", theta_bar_rad, 1e-3, 10.0, "normalization of theta_rms in A.10, rad");
    v.num("d_bar_m", d_bar_m, 1e-3, 100.0, "normalization of the start distance d0 in A.10, m");
    v.num("camera_axis_B", camera_axis_B, -1.0, 1.0, "camera optical axis in the body frame (unit)");
    v.num("ground_z_m", ground_z_m, -100.0, 100.0, "ground height in W, m");
    v.num("ground_clearance_m", ground_clearance_m, 0.0, 10.0, "min height above ground on the approach, m");
    v.section("limits", limits);
    v.num("n_replan_durations", n_replan_durations, 1, 64, "durations tried when replanning (A.5.1)");
    v.num("replan_spread", replan_spread, 0.0, 0.9, "relative spread of the replanning durations");
    v.num("replan_min_duration_s", replan_min_duration_s, 0.0, 10.0, "no replanning below this remaining time, s");
  }
};

struct ApproachPlan {
  MinJerkPrimitive prim{AxisState3{}, AxisState3{}, 1.0};
  double cost = 0.0, theta_rms_rad = 0.0, d0_m = 0.0;
  int candidate = -1;  // index in the sampling order (-1: replanned or none)
  int n_samples = 0;
  std::array<double, kMaxApproachSamples> t_s{};    // sample times
  std::array<double, kMaxApproachSamples> yaw_rad{};  // A.8 yaw at t_s
  bool ok = false;
};

struct CandidateEval {
  double cost = 0.0, theta_rms_rad = 0.0, d0_m = 0.0;
  bool feasible = false;
};

struct ReplanResult {
  bool replanned = false;  // false: the previous plan is kept (A.5.1)
  double duration_s = 0.0;
  Feasibility last_check = Feasibility::Indeterminate;
};

class GapApproachPlanner {
 public:
  explicit GapApproachPlanner(const ApproachParams& params);

  // Full sampling (A.2.3–A.2.5) from hover at p_hover_W; the result becomes the current plan.
  const ApproachPlan& plan(const Eigen::Vector3d& p_hover_W, const GapPose& gap, const TraverseTrajectory& traverse);
  // From `current` to the same traverse start in ~t_remaining_s (A.5.1). Needs a prior plan().
  ReplanResult replan(const AxisState3& current, double t_remaining_s);

  const ApproachPlan& current() const { return plan_; }
  int n_candidates() const;
  // Candidate `index` of plan()'s sampling order, evaluated fully (cost and feasibility).
  CandidateEval evaluate_candidate(int index, const Eigen::Vector3d& p_hover_W, const GapPose& gap,
                                   const TraverseTrajectory& traverse) const;
  MinJerkPrimitive candidate(int index, const Eigen::Vector3d& p_hover_W, const TraverseTrajectory& traverse) const;
  // Yaw of A.8 at time t along the current plan.
  double yaw_at(double t_s) const;

 private:
  double cost_of(const MinJerkPrimitive& prim, const Eigen::Vector3d& p_G, double& theta_rms, double& d0) const;
  bool feasible(const MinJerkPrimitive& prim, Feasibility& why) const;
  void fill_yaw(ApproachPlan& plan) const;

  ApproachParams params_;
  Eigen::Vector3d r3_B_;
  double k_;  // ⟨r3, z_b⟩, fixed by the mount
  Eigen::Vector3d p_gap_W_ = Eigen::Vector3d::Zero();
  AxisState3 target_;
  ApproachPlan plan_;
};

}  // namespace swiftlet::planning
