// SPDX-License-Identifier: Apache-2.0
// Reactive avoidance of moving obstacles by artificial potential fields (thesis D.3.2), run on
// every obstacle update (per event packet): vehicle state, goal and up to kMaxObstacles obstacle
// ellipsoids with their estimated velocities in; a velocity command out (the thesis' choice,
// D.26) for the position controller, with the terms that made it for logging.
//   repulsive, per obstacle: ‖ẋ_i‖ k_r,i (1 − (1 − e^{γη_i}) / (1 − e^{γη_0})) θ_i,n   (D.15, D.19)
//     η_i: distance to the ellipsoid's surface minus the vehicle radius (Eberly, [37]);
//     θ_i = ∇η_i × ẋ_i / ‖·‖ (D.16), projected off the heading (D.17); F_z = |F_z|;
//     k_r,i = k_r,0 e^{−λ_decay (t − t_detection,i)} (D.20), the obstacle expires below k_r,τ;
//   attractive: conical far from the goal, polynomial within e_0 (D.22–D.23);
//   output: ẋ = F_total (D.26), or its integral ẍ = F_total (D.25) / F_total / m (D.24); ‖ẋ‖ ≤ v_max.
// Pure but for the integrator state of the D.24/D.25 modes; nothing allocates.
#pragma once
#include <array>
#include <span>

#include <Eigen/Core>

#include "pipelines/planning/ellipsoid_distance.hpp"

namespace swiftlet::planning {

inline constexpr int kMaxObstacles = 8;

// The repulsive direction θ_i. Cross is the thesis' D.16: ∇η_i × ẋ_i, perpendicular to the line
// of sight and to the obstacle's velocity, so it moves the vehicle *around* the obstacle's line of
// flight (tangentially: it does not widen the miss, it turns it). Flying to a goal behind the
// obstacle that is the thesis' intent; hovering under a ball thrown straight at it the miss starts
// near zero, θ is decided by the velocity estimate's noise and turns as the vehicle moves. Away
// (ours) is ∇η_i's component perpendicular to ẋ_i: straight away from the line of flight, which
// widens the miss the vehicle already has and keeps its direction as it moves. Both have the norm
// sin∠(∇η_i, ẋ_i), so min_cross_sin and the head-on fallback apply to both alike.
enum class RepulsiveDirection { Cross, Away };

// The thesis gives no numbers for its field; it flies towards a goal at ‖v_des‖ = 1.5 m/s (D.2.2,
// so k_a = 1.5 per D.23), detects up to 1.5 m away (D.3.4) and dodges balls thrown at up to
// 10 m/s from ~3 m (D.1.4). Every other value is ours, tuned on the closed-loop test in
// tests/unit/planning/potential_field_test.cpp (7 m/s balls at a hovering vehicle that tracks the
// command with a 0.1 s lag: k_r0 0.6 → 1.0, v_max 4 → 5 and η_0 1.5 → 2.0 m took the closest
// approach of the centres from 0.31–0.34 m, hits, to 0.65–0.76 m; 10 m/s balls, 0.39–0.43 m,
// still hit: ball and vehicle radii sum to 0.43 m).
struct PotentialFieldParams {
  // D.19 multiplies k_r by the obstacle's speed, so with the velocity output (D.26) k_r is the
  // dodging speed per unit obstacle speed (dimensionless; 1/s for D.25, N s/m for D.24).
  double k_r0 = 1.0;
  // γ of D.15: > 0 keeps the force near k_r over most of [0, η_0] and lets it rise steeply at η_0
  // (Fig. D.15b); → 0 gives a linear ramp. 1/m.
  double gamma_per_m = 3.0;
  double eta0_m = 2.0;  // influence distance η_0, m
  double lambda_decay_per_s = 4.0;  // D.20
  // k_r,τ of D.20 as a fraction of k_r,0: an obstacle unseen for ln(1/ratio)/λ_decay (here 1.15 s)
  // has expired and exerts no force.
  double k_r_tau_ratio = 0.01;
  // The vehicle's radius subtracted from η_i (D.3.2). Ours: the thesis' dodging quadrotor has a
  // 50 cm motor-to-motor diagonal with 6" props (D.3.3): 0.25 m + 0.076 m.
  double vehicle_radius_m = 0.33;
  // θ_i of D.16 is undefined when the obstacle moves along ∇η_i (straight at the vehicle's closest
  // point). Below this sine of the angle between them θ_i is replaced by the direction ⟂ ẋ_i
  // closest to up (horizontal ⟂ heading for a vertical ẋ_i): ours, not in the thesis.
  double min_cross_sin = 0.05;
  RepulsiveDirection direction = RepulsiveDirection::Cross;
  double k_a_mps = 1.5;  // attractive constant k_a = ‖v_des‖ (D.23), m/s
  double e0_m = 1.0;     // crossover e_0 of D.22 between the polynomial and conical parts, m
  double gamma_a = 1.0;  // γ_a of D.22: 1, the magnitude falls linearly to 0 at the goal (Fig. D.16)
  double v_max_mps = 5.0;  // saturation of ‖ẋ‖, m/s
  // 0: ẋ = F_total (D.26, the thesis' choice); 1: ẍ = F_total (D.25); 2: ẍ = F_total / m (D.24).
  int output_mode = 0;
  double mass_kg = 0.86;  // m of D.24: the thesis' dodging platform (DESIGN §9, dodge_860g)

  template <class V> void visit(V& v) {
    v.num("k_r0", k_r0, 0.0, 100.0, "initial repulsive constant k_r,0 (D.19, D.20), dodge speed per obstacle speed");
    v.num("gamma_per_m", gamma_per_m, -50.0, 50.0, "shape gamma of the repulsive magnitude (D.15), 1/m");
    v.num("eta0_m", eta0_m, 0.01, 20.0, "influence distance eta_0 of the repulsive field (D.15), m");
    v.num("lambda_decay_per_s", lambda_decay_per_s, 0.0, 1000.0, "decay rate of an unseen obstacle's k_r (D.20), 1/s");
    v.num("k_r_tau_ratio", k_r_tau_ratio, 0.0, 1.0, "k_r,tau / k_r,0: an obstacle whose k_r decays below expires (D.20)");
    v.num("vehicle_radius_m", vehicle_radius_m, 0.0, 5.0, "vehicle radius subtracted from the ellipsoid distance, m");
    v.num("min_cross_sin", min_cross_sin, 0.0, 1.0,
          "below this |sin| between grad eta and the obstacle velocity, theta falls back to up-perpendicular");
    v.choice("direction", direction, {{"cross", RepulsiveDirection::Cross}, {"away", RepulsiveDirection::Away}},
             "repulsive direction: cross (D.16, around the obstacle's line of flight) | away (from it)");
    v.num("k_a_mps", k_a_mps, 0.0, 50.0, "attractive constant k_a = |v_des| (D.23), m/s");
    v.num("e0_m", e0_m, 1e-3, 100.0, "crossover distance e_0 of the attractive field (D.22), m");
    v.num("gamma_a", gamma_a, 0.0, 10.0, "exponent gamma_a of the attractive field within e_0 (D.22)");
    v.num("v_max_mps", v_max_mps, 0.0, 50.0, "saturation of the commanded speed, m/s");
    v.num("output_mode", output_mode, 0, 2, "0: velocity = F (D.26); 1: acceleration = F (D.25); 2: acceleration = F/m (D.24)");
    v.num("mass_kg", mass_kg, 0.01, 100.0, "vehicle mass m of D.24, kg");
  }
};

struct Obstacle {
  Ellipsoid ellipsoid;                            // W (min_volume_ellipsoid of the D.12 points)
  Eigen::Vector3d v_W = Eigen::Vector3d::Zero();  // estimated velocity ẋ_i (obstacle KF), m/s
  double age_s = 0.0;                             // t − t_detection,i, s
};

struct PotentialFieldInput {
  Eigen::Vector3d p_WB = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_WB = Eigen::Vector3d::Zero();       // starts the D.24/D.25 integrators
  Eigen::Vector3d heading_W = Eigen::Vector3d::UnitX(); // θ_quadrotor of D.17: the body x axis in W
  Eigen::Vector3d p_goal_W = Eigen::Vector3d::Zero();
  std::span<const Obstacle> obstacles = {};             // the first kMaxObstacles are used
};

struct ObstacleTerm {
  double eta_m = 0.0;  // η_i: signed surface distance minus the vehicle radius (< 0: touching), m
  double k_r = 0.0;    // k_r,i(t) of D.20
  Eigen::Vector3d closest_W = Eigen::Vector3d::Zero();  // closest point on the ellipsoid
  Eigen::Vector3d F_r_W = Eigen::Vector3d::Zero();      // D.19 with F_z = |F_z|
  bool expired = false;      // k_r,i < k_r,τ: no force, the tracker may drop the obstacle
  bool cross_fallback = false;  // θ_i from the fallback of min_cross_sin
};

struct PotentialFieldOutput {
  Eigen::Vector3d v_cmd_W = Eigen::Vector3d::Zero();  // the command, ‖·‖ ≤ v_max
  Eigen::Vector3d F_total_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d F_a_W = Eigen::Vector3d::Zero();    // D.23
  Eigen::Vector3d F_r_W = Eigen::Vector3d::Zero();    // D.21
  bool saturated = false;
  int n_dropped = 0;  // obstacles beyond kMaxObstacles, ignored
  int n_terms = 0;
  std::array<ObstacleTerm, kMaxObstacles> terms{};
};

// D.15 with η clamped to [0, ∞): 1 at η ≤ 0, 0 from η_0 on; the linear ramp at γ = 0.
double repulsive_profile(double eta_m, double eta0_m, double gamma_per_m);

// One obstacle's repulsive force (D.15–D.20), from the vehicle position and heading.
ObstacleTerm repulsive_force(const Obstacle& obstacle, const Eigen::Vector3d& p_WB, const Eigen::Vector3d& heading_W,
                             const PotentialFieldParams& params);

// D.23, e = p_goal − p_WB.
Eigen::Vector3d attractive_force(const Eigen::Vector3d& e_W, const PotentialFieldParams& params);

class PotentialField {
 public:
  explicit PotentialField(const PotentialFieldParams& params) : params_(params) {}
  const PotentialFieldParams& params() const { return params_; }

  // dt_s: time since the previous step (used only by the D.24/D.25 integrators).
  PotentialFieldOutput step(const PotentialFieldInput& in, double dt_s);
  // The next D.24/D.25 step starts again from the vehicle's velocity.
  void reset() { started_ = false; }

 private:
  PotentialFieldParams params_;
  Eigen::Vector3d v_cmd_W_ = Eigen::Vector3d::Zero();
  bool started_ = false;
};

}  // namespace swiftlet::planning
