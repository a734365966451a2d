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
  // Horizon at zero urgency (above the pad): the longest candidate trusts the prediction this far
  // ahead. Tracking a turning pad at the full horizon cuts inside its curve (the selected
  // candidate aims seconds ahead along the arc); a short one follows it.
  double near_horizon_s = 3.0;
  double min_duration_s = 0.3;      // shortest candidate
  double ground_z_m = 0.0;          // world height of the ground
  double ground_margin_m = 0.2;     // candidates may not reach below ground + margin
  double replace_end_change_m = 0.25;  // a new candidate executes only if its end moved this much
  // Perception limit (ours, not in F.2.4): the down camera tilts with the thrust vector, and an
  // aggressive pursuit tilts the pad out of its view (tilt + pad angle > half the field of view),
  // so candidates keep the thrust direction within this angle of vertical. 90: off.
  double max_tilt_deg = 90.0;
  // Selection cost ∫‖jerk‖² dt + time_weight · T. F.2.4 selects by jerk cost alone (0 here),
  // which favours the longest, gentlest candidate: one that trusts the platform's prediction
  // furthest ahead and lets the pad drift out of view while the vehicle catches up. A time
  // weight makes the vehicle close in sooner, within the tilt limit. The caller scales it by an
  // urgency in [0, 1] (far from the pad: 1; above it, where smooth tracking matters: 0).
  double time_weight = 0.0;
  InputLimits limits;

  template <class V> void visit(V& v) {
    v.num("n_candidates", n_candidates, 1, 1000, "prediction times sampled over the horizon (F.2.4)");
    v.num("horizon_s", horizon_s, 0.1, 30.0, "fixed prediction horizon (at full urgency), s");
    v.num("near_horizon_s", near_horizon_s, 0.1, 30.0, "prediction horizon at zero urgency (above the pad), s");
    v.num("min_duration_s", min_duration_s, 0.05, 30.0, "shortest candidate duration, s");
    v.num("ground_z_m", ground_z_m, -1e3, 1e3, "ground height in W, m");
    v.num("ground_margin_m", ground_margin_m, 0.0, 10.0, "clearance every candidate keeps above the ground, m");
    v.num("replace_end_change_m", replace_end_change_m, 0.0, 100.0,
          "end-point change that makes a new candidate replace the executing one, m");
    v.num("max_tilt_deg", max_tilt_deg, 1.0, 90.0,
          "largest thrust tilt a candidate may need (keeps the pad in the down camera's view), deg");
    v.num("time_weight", time_weight, 0.0, 1e9, "weight of the candidate duration in the selection cost, 1/s^6");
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
  double max_tilt_rad = 0.0;   // largest thrust tilt along the candidate
  bool within_tilt = true;     // false: the least-tilt fallback (no candidate met max_tilt_deg)
  Eigen::Vector3d end_p = Eigen::Vector3d::Zero();
};

struct LandingPlanStats {
  int feasible = 0;
  int rejected_inputs = 0;
  int rejected_ground = 0;
  int rejected_tilt = 0;
};

// Largest angle between the thrust direction a(t) − g and vertical on [0, T] (π if the
// candidate needs downward thrust). Evaluated on a dense grid (64 intervals, plus the ends):
// a(t) is a cubic, smooth over the candidate, and the limit it is compared with is a perception
// margin rather than a hard actuator bound.
double max_tilt(const MinJerkPrimitive& prim);

class LandingPlanner {
 public:
  explicit LandingPlanner(const LandingPlannerParams& params) : params_(params) {}
  const LandingPlannerParams& params() const { return params_; }

  // Duration of candidate k (0-based): uniform over (0, H], at least min_duration_s, with H
  // from near_horizon_s (urgency 0) to horizon_s (urgency 1).
  double duration(int k, double urgency = 1.0) const;

  // Best feasible candidate from `from` to target(t_k) for all k; target(t) is the aim point t
  // seconds from now. If every ground- and input-feasible candidate exceeds the tilt limit (a
  // pursuit that cannot keep the pad in view), the one needing the least tilt is returned,
  // marked within_tilt = false: closing in as gently as possible beats holding a stale plan.
  // Empty if none is feasible.
  template <class Target>
  std::optional<LandingCandidate> plan(const AxisState3& from, const Target& target, LandingPlanStats* stats = nullptr,
                                       double urgency = 1.0) const {
    std::optional<LandingCandidate> best;
    std::optional<LandingCandidate> least_tilt;
    LandingPlanStats st;
    for (int k = 0; k < params_.n_candidates; ++k) {
      const double T = duration(k, urgency);
      const TargetState aim = target(T);
      evaluate(from, aim, T, k, urgency * params_.time_weight, best, least_tilt, st);
    }
    if (stats != nullptr) *stats = st;
    return best ? best : least_tilt;
  }

  // The executing candidate is replaced by `fresh` only if their end points (both evaluated at
  // their end times) differ by more than replace_end_change_m.
  bool should_replace(const LandingCandidate& executing, const LandingCandidate& fresh) const {
    return (fresh.end_p - executing.end_p).norm() > params_.replace_end_change_m;
  }

 private:
  void evaluate(const AxisState3& from, const TargetState& aim, double T, int k, double time_weight,
                std::optional<LandingCandidate>& best, std::optional<LandingCandidate>& least_tilt,
                LandingPlanStats& st) const;
  LandingPlannerParams params_;
};

}  // namespace swiftlet::planning
