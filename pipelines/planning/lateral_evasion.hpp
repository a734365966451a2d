// SPDX-License-Identifier: Apache-2.0
// The time-optimal lateral avoidance of App. C made flyable (`avoidance.method: evade`): when a
// tracked obstacle lies in the vehicle's corridor ahead, side-step it perpendicular to the flight
// direction in the horizontal plane, rest to rest laterally, with the bang-bang of (C.6): +ū for
// t̂ = √(d/ū), then −ū for t̂, keeping the longitudinal velocity (u_1 = 0, Sec. C.2.1). This is the
// manoeuvre the model's safe speed (C.9) assumes, so flying it against a static obstacle tests the
// model (issue 10's closed-loop validation); it is also the better overlay for static obstacles in
// forward flight than the potential field, which is built for objects thrown at a hovering vehicle.
//
// d is what clears the obstacle: its half-extent across the corridor (the ellipsoid's support
// along the lateral axis) plus the vehicle's radius and a margin, minus the lateral offset the
// vehicle already has: (C.5)'s r, which head-on is r_v + r_o (as analysis::Agility takes it).
// The input ±ū follows the switching curve of (C.5) from the vehicle's own lateral state (the
// feedback form of C.6): the output is a reference (p, v, a) for the avoidance's position
// controller whose lateral part is that input alone (p and v are the vehicle's own), the
// longitudinal and vertical parts the kept velocity at the start's height. Plain arithmetic on
// fixed state.
#pragma once
#include <cstdint>
#include <span>

#include <Eigen/Core>

#include "core/msg/reference.hpp"
#include "pipelines/planning/potential_field.hpp"

namespace swiftlet::planning {

struct LateralEvasionParams {
  // ū_2, m/s²; 0: g tan(max_tilt) of the avoidance's attitude limit (ObstacleAvoidance fills it).
  double accel_mps2 = 0.0;
  double vehicle_radius_m = 0.25;  // r_v: half the dodging quadrotor's 50 cm diagonal (C.5)
  // The switch from +ū to −ū is decided on the lateral state predicted this far ahead: a
  // quadrotor reverses its acceleration by rolling through the vertical, which at its rate limit
  // takes 2 atan(ū/g) / ω_max, and switching half of that early brings its lateral speed to zero
  // at d, as (C.6)'s, rather than past d (which would beat the model by not stopping). < 0:
  // atan(ū/g) / max_rate of the avoidance (ObstacleAvoidance fills it).
  double switch_lead_s = -1.0;
  double margin_m = 0.0;           // added to d
  // Once at rest laterally the side-step eases out by this much more over ease_s (smoothstep):
  // (C.6) ends exactly tangent to the obstacle.
  double ease_out_m = 0.05;
  double ease_s = 0.15;
  // After the manoeuvre the overlay holds the offset while an obstacle is still ahead within
  // twice the corridor, and this long after.
  double hold_s = 0.3;
  // Below this horizontal speed the flight direction is the heading (hovering: no corridor ahead
  // from the velocity).
  double min_speed_mps = 0.3;

  template <class V> void visit(V& v) {
    v.num("accel_mps2", accel_mps2, 0.0, 100.0, "lateral acceleration u_2 of the bang-bang side-step (C.6), m/s^2; 0: g tan(max_tilt)");
    v.num("vehicle_radius_m", vehicle_radius_m, 0.0, 5.0, "vehicle radius r_v added to the obstacle's half-extent, m");
    v.num("switch_lead_s", switch_lead_s, -1.0, 1.0,
          "the bang-bang's switch is decided on the state predicted this far ahead, s; < 0: atan(u/g) / max_rate");
    v.num("margin_m", margin_m, 0.0, 5.0, "extra lateral clearance of the side-step, m");
    v.num("ease_out_m", ease_out_m, 0.0, 5.0, "further lateral offset eased in after the side-step ends, m");
    v.num("ease_s", ease_s, 0.01, 10.0, "duration of the ease-out after the side-step, s");
    v.num("hold_s", hold_s, 0.0, 10.0, "the overlay holds the offset this long after the last obstacle ahead, s");
    v.num("min_speed_mps", min_speed_mps, 0.0, 10.0, "below this speed the corridor follows the heading, m/s");
  }
};

struct EvasionInput {
  int64_t t_ns = 0;
  Eigen::Vector3d p_WB = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_WB = Eigen::Vector3d::Zero();
  Eigen::Vector3d heading_W = Eigen::Vector3d::UnitX();
  std::span<const Obstacle> obstacles = {};
};

struct EvasionOutput {
  bool active = false;   // fly `reference`
  bool started = false;  // a side-step began at this step
  msg::ReferenceState reference;
  double clearance_m = 1e9;  // smallest lateral clearance of an obstacle ahead in the corridor (< 0: inside it)
};

class LateralEvasion {
 public:
  explicit LateralEvasion(const LateralEvasionParams& params);
  EvasionOutput step(const EvasionInput& in);
  void reset();

  enum class Phase { Accelerate, Decelerate, Hold };
  bool manoeuvring() const { return t0_ns_ >= 0; }
  Phase phase() const { return phase_; }
  double displacement_m() const { return d_m_; }    // d of the current side-step
  double switching_time_s() const { return t_hat_s_; }  // t̂ = √(d/ū) (C.6)

 private:
  LateralEvasionParams params_;
  int64_t t0_ns_ = -1;  // start of the current side-step, -1: none
  Eigen::Vector3d p0_W_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d v1_W_ = Eigen::Vector3d::Zero();  // the kept longitudinal velocity
  Eigen::Vector3d e2_W_ = Eigen::Vector3d::UnitY(); // the side-step's direction
  double d_m_ = 0.0, t_hat_s_ = 0.0;
  Phase phase_ = Phase::Accelerate;
  int64_t hold_ns_ = 0;
  int64_t last_near_ns_ = -1;
};

}  // namespace swiftlet::planning
