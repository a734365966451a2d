// SPDX-License-Identifier: Apache-2.0
// The avoidance of D.3.2 as one pipeline, run on every obstacle detection (one per event packet,
// ~1 ms): the detected obstacles' centres and six points (D.12) in W (D.11, done by the caller
// with the body pose at the detection's stamp: perception::obstacle_points_W) feed the tracker (D.3.1 correspondence + constant-velocity
// KF); each track keeps the minimum-volume ellipsoid (Khachiyan) of its latest six points, moved
// to where its filter predicts the centre now; the potential field (D.15–D.23) around the
// mission's set-point gives the velocity command (D.26).
//
// The Dodge overlay (DESIGN §3) adds the field to whatever the mission flies: the command is the
// set-point's velocity plus the field's total force, v_cmd = v_ref + F_a(p_ref − p) + Σ F_r,i,
// saturated at v_max. Hovering (v_ref = 0) this is the thesis' command with the hover point as the
// goal; flying to a goal, the set-point moves at the mission's speed and F_a pulls the vehicle back
// onto it. The overlay is on from the first repulsive force above min_force_mps until release_s
// after the last one, so the vehicle is back near its set-point before the mission's controller
// takes over again.
//
// method = evade replaces the field by App. C's time-optimal side-step (LateralEvasion): for
// static obstacles in forward flight, the manoeuvre the perception-latency model assumes. The
// output is then a reference (p, v, a) to fly instead of a velocity. Fixed-size state; nothing
// allocates.
#pragma once
#include <array>
#include <cstdint>

#include <Eigen/Core>

#include <span>
#include "pipelines/estimation/obstacle_kf.hpp"
#include "pipelines/planning/lateral_evasion.hpp"
#include "pipelines/planning/min_volume_ellipsoid.hpp"
#include "pipelines/planning/potential_field.hpp"

namespace swiftlet::planning {

struct ObstacleAvoidanceParams {
  enum class Method { Field, Evade };
  Method method = Method::Field;
  estimation::ObstacleKfParams tracker;
  PotentialFieldParams field;
  LateralEvasionParams evade;
  MveeParams ellipsoid;
  // Ours (the thesis gives none): a repulsive term weaker than this does not switch the overlay on
  // (an obstacle at the edge of η_0 or nearly expired), and the overlay stays on this long after
  // the last term above it.
  double min_force_mps = 0.05;
  double release_s = 0.4;
  // The velocity controller that tracks v_cmd (the position controller with zero position error):
  // its velocity gain, 1/s. 10/s is the 0.1 s lag the field was tuned for (potential_field.hpp),
  // 2.5 times the mission controller's k_v.
  double velocity_gain_per_s = 10.0;
  // … and its attitude loop: a dodge must tilt within tens of milliseconds, so the tilt gain, the
  // tilt limit and the rate limit are the avoidance's own, not the mission controller's (whose
  // 8/s tilt gain alone is a 125 ms lag, more than half a 7 m/s ball's time in view).
  double tilt_gain_per_s = 20.0;
  double max_tilt_rad = 1.0;
  double max_rate_radps = 15.0;

  template <class V> void visit(V& v) {
    v.choice("method", method, {{"field", Method::Field}, {"evade", Method::Evade}},
             "field: the potential field of D.3.2 | evade: the time-optimal side-step of App. C (C.6)");
    v.section("tracker", tracker);
    v.section("field", field);
    v.section("evade", evade);
    v.section("ellipsoid", ellipsoid);
    v.num("min_force_mps", min_force_mps, 0.0, 100.0, "weakest repulsive term that switches the Dodge overlay on, m/s");
    v.num("release_s", release_s, 0.0, 10.0, "the overlay stays on this long after the last repulsive term, s");
    v.num("velocity_gain_per_s", velocity_gain_per_s, 0.1, 100.0, "velocity gain of the controller tracking v_cmd, 1/s");
    v.num("tilt_gain_per_s", tilt_gain_per_s, 0.1, 100.0, "tilt gain of the controller tracking v_cmd, 1/s");
    v.num("max_tilt_rad", max_tilt_rad, 0.05, 1.5, "tilt limit while dodging, rad");
    v.num("max_rate_radps", max_rate_radps, 0.1, 50.0, "body-rate limit while dodging, rad/s");
  }
};

// One located obstacle of a detection, in W.
struct ObstacleInW {
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();
  std::array<Eigen::Vector3d, 6> points_W{};
};

struct AvoidanceInput {
  int64_t t_ns = 0;
  Eigen::Vector3d p_WB = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_WB = Eigen::Vector3d::Zero();
  Eigen::Vector3d heading_W = Eigen::Vector3d::UnitX();  // body x axis in W (D.17)
  Eigen::Vector3d p_ref_W = Eigen::Vector3d::Zero();     // the mission's set-point now: F_a's goal
  Eigen::Vector3d v_ref_W = Eigen::Vector3d::Zero();
};

struct AvoidanceOutput {
  bool active = false;      // the Dodge overlay is on: fly v_cmd_W, or `reference` with evade
  Eigen::Vector3d v_cmd_W = Eigen::Vector3d::Zero();
  bool has_reference = false;  // evade: fly this reference (p, v, a), not v_cmd_W
  msg::ReferenceState reference;
  int tracks = 0;           // obstacles tracked (each one a field term)
  double min_eta_m = 0.0;   // nearest ellipsoid surface minus the vehicle radius (1e9: none)
  double max_force_mps = 0.0;  // strongest repulsive term
  PotentialFieldOutput field;
  bool evasion_started = false;  // evade: a side-step began at this step
};

class ObstacleAvoidance {
 public:
  explicit ObstacleAvoidance(const ObstacleAvoidanceParams& params);

  // The obstacles located in one detection at t_ns (at most ObstacleTracker::kMaxTracks are used).
  void add_detection(int64_t t_ns, std::span<const ObstacleInW> obstacles);
  // The field at in.t_ns over the current tracks.
  AvoidanceOutput step(const AvoidanceInput& in);
  void reset();

  const ObstacleAvoidanceParams& params() const { return params_; }
  const estimation::ObstacleTracker& tracker() const { return tracker_; }
  const LateralEvasion& evasion() const { return evasion_; }
  uint64_t detections_used() const { return used_; }

 private:
  // A track's shape: the ellipsoid of its latest six points, relative to the centre measured with them.
  struct Shape {
    uint32_t id = 0;
    Eigen::Matrix3d A = Eigen::Matrix3d::Identity();
    Eigen::Vector3d offset_W = Eigen::Vector3d::Zero();
  };
  Shape* shape_of(uint32_t id);

  ObstacleAvoidanceParams params_;
  estimation::ObstacleTracker tracker_;
  PotentialField field_;
  LateralEvasion evasion_;
  std::array<Shape, estimation::ObstacleTracker::kMaxTracks> shapes_{};
  std::array<Obstacle, estimation::ObstacleTracker::kMaxTracks> obstacles_{};
  int64_t last_force_ns_ = -1;
  int64_t last_step_ns_ = -1;
  uint64_t used_ = 0;
};

}  // namespace swiftlet::planning
