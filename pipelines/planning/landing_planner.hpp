// SPDX-License-Identifier: Apache-2.0
// Candidate planner for following and landing on a moving platform (App. F.2.4, Fig. F.5): at
// each replanning tick, n prediction times t_k sample a fixed-duration horizon uniformly; each
// candidate is the minimum-jerk primitive from the current state to the platform's predicted
// state at t_k (position offset by the hover height, the platform's velocity and acceleration);
// candidates exceeding the input limits or reaching below the ground are rejected, and the one
// with the least jerk cost (an upper bound on the inputs' effort, [129]) is selected. A new
// selection replaces the executing one only if its end point differs significantly (F.2.6,
// "Platform tracking"). Pure: the platform prediction is a callable (estimation/platform_ekf).
#pragma once
#include <optional>

#include <Eigen/Core>

#include "pipelines/planning/input_feasibility.hpp"
#include "pipelines/planning/min_jerk_primitive.hpp"

namespace swiftlet::planning {

struct LandingPlannerParams {
  int n_candidates = 20;
  double horizon_s = 3.0;           // prediction horizon sampled by the candidates' durations
  double min_duration_s = 0.3;      // shortest candidate
  double ground_z_m = 0.0;          // world height of the ground
  double ground_margin_m = 0.2;     // candidates may not reach below ground + margin
  double replace_end_change_m = 0.25;  // a new candidate executes only if its end moved this much
  InputLimits limits;

  template <class V> void visit(V& v) {
    v.num("n_candidates", n_candidates, 1, 1000, "prediction times sampled over the horizon (F.2.4)");
    v.num("horizon_s", horizon_s, 0.1, 30.0, "fixed prediction horizon, s");
    v.num("min_duration_s", min_duration_s, 0.05, 30.0, "shortest candidate duration, s");
    v.num("ground_z_m", ground_z_m, -1e3, 1e3, "ground height in W, m");
    v.num("ground_margin_m", ground_margin_m, 0.0, 10.0, "clearance every candidate keeps above the ground, m");
    v.num("replace_end_change_m", replace_end_change_m, 0.0, 100.0,
          "end-point change that makes a new candidate replace the executing one, m");
    v.section("limits", limits);
  }
};

// What the planner aims at: the platform's predicted state plus the offset above it.
struct TargetState {
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  Eigen::Vector3d v = Eigen::Vector3d::Zero();
  Eigen::Vector3d a = Eigen::Vector3d::Zero();
};

struct LandingCandidate {
  MinJerkPrimitive primitive{AxisState3{}, AxisState3{}, 1.0};
  int index = -1;
  double cost = 0.0;
  Eigen::Vector3d end_p = Eigen::Vector3d::Zero();
};

struct LandingPlanStats {
  int feasible = 0;
  int rejected_inputs = 0;
  int rejected_ground = 0;
};

class LandingPlanner {
 public:
  explicit LandingPlanner(const LandingPlannerParams& params) : params_(params) {}
  const LandingPlannerParams& params() const { return params_; }

  // Duration of candidate k (0-based): uniform over (0, horizon], at least min_duration_s.
  double duration(int k) const;

  // Best feasible candidate from `from` to target(t_k) for all k; target(t) is the aim point t
  // seconds from now. Empty if none is feasible.
  template <class Target>
  std::optional<LandingCandidate> plan(const AxisState3& from, const Target& target, LandingPlanStats* stats = nullptr) const {
    std::optional<LandingCandidate> best;
    LandingPlanStats st;
    for (int k = 0; k < params_.n_candidates; ++k) {
      const double T = duration(k);
      const TargetState aim = target(T);
      evaluate(from, aim, T, k, best, st);
    }
    if (stats != nullptr) *stats = st;
    return best;
  }

  // The executing candidate is replaced by `fresh` only if their end points (both evaluated at
  // their end times) differ by more than replace_end_change_m.
  bool should_replace(const LandingCandidate& executing, const LandingCandidate& fresh) const {
    return (fresh.end_p - executing.end_p).norm() > params_.replace_end_change_m;
  }

 private:
  void evaluate(const AxisState3& from, const TargetState& aim, double T, int k, std::optional<LandingCandidate>& best,
                LandingPlanStats& st) const;
  LandingPlannerParams params_;
};

}  // namespace swiftlet::planning
