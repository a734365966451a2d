// SPDX-License-Identifier: Apache-2.0
// The perception-latency model of Appendix C: how fast a robot that holds its forward speed and
// can only swerve may fly at a static obstacle, given sensing range s, latency τ and agility ū.
// Time to contact (C.3), bang-bang avoidance (C.5–C.6), tolerable latency (C.8), safe speed (C.9),
// its sensitivity (Sec. C.7, Fig. C.5), several obstacles (Sec. C.8); range and latency of frame
// cameras (C.10, C.11, Sec. C.9.2, C.10.2) and event cameras (Sec. C.11.1, C.12–C.14), and the
// joint solve of (C.9) with (C.14). Pure functions: no state, no I/O, no allocation.
#pragma once
#include <cmath>
#include <span>

namespace swiftlet::analysis {

// The robot's lateral agility against one obstacle (C.2.1, C.5): the bound ū_2 on its lateral
// acceleration and the lateral distance r it must cover to pass the obstacle tangentially. The
// case study (C.4.3) takes r = r_v + r_o = 0.25 + 0.5 = 0.75 m — what Table C.1 is computed with
// (C.2.1 calls 2(r_v + r_o) the expanded obstacle's width, of which r is the half).
struct Agility {
  double accel_mps2 = 25.0;  // ū_2 (may be +inf: the infinitely agile limit)
  double radius_m = 0.75;    // r
};

// What the robot perceives (C.2.1): an obstacle enters the sensing area at distance s; the
// avoidance manoeuvre starts τ later (sensor plus processing).
struct Perception {
  double range_m = 0.0;    // s
  double latency_s = 0.0;  // τ
};

// C.3: t_c = s / v̂_1.
double time_to_contact_s(double range_m, double speed_mps);

// C.6: the time-optimal solution of (C.5), full acceleration until the switch at √(r/ū), full
// deceleration until t_s = 2√(r/ū), where p_2 = r and v_2 = 0.
struct BangBang {
  double switch_time_s = 0.0;     // t̂
  double avoidance_time_s = 0.0;  // t_s
};
BangBang bang_bang(const Agility& agility);
double avoidance_time_s(const Agility& agility);  // C.6, t_s

// The lateral state p_2, v_2 at time t of the bang-bang input (C.6) integrated through (C.2) from
// rest; it holds (r, 0) after t_s.
struct LateralState {
  double p_m = 0.0;
  double v_mps = 0.0;
};
LateralState bang_bang_state(double t_s, const Agility& agility);

// C.7: whether the avoidance (C.6) ends before contact: s / v̂_1 − τ ≥ t_s.
bool avoids(const Perception& perception, double speed_mps, const Agility& agility);

// C.8: τ̄ = s / v̂_1 − 2√(r/ū), the largest latency that still avoids at speed v̂_1; negative
// where no sensor is fast enough (more range or agility needed).
double max_latency_s(double range_m, double speed_mps, const Agility& agility);

// C.9: v̄_1 = s / (τ + 2√(r/ū)), the largest speed that still avoids (C.8 solved for the speed).
double max_speed_mps(const Perception& perception, const Agility& agility);

// Sec. C.7 (Fig. C.5): the partial derivatives of v̄ (C.9) with D = τ + t_s:
//   ∂v̄/∂s = 1/D, ∂v̄/∂τ = −s/D², ∂v̄/∂ū = s √r ū^(−3/2) / D², ∂v̄/∂r = −s / (D² √(r ū)),
// and the elasticities (x/v̄) ∂v̄/∂x — the % change of v̄ per % change of x near the point:
//   range 1, latency −τ/D, accel (t_s/2)/D, radius −(t_s/2)/D.
struct SpeedSensitivity {
  double speed_mps = 0.0;
  double d_range_per_s = 0.0;       // ∂v̄/∂s, (m/s)/m
  double d_latency_mps2 = 0.0;      // ∂v̄/∂τ, (m/s)/s
  double d_accel_s = 0.0;           // ∂v̄/∂ū, (m/s)/(m/s²)
  double d_radius_per_s = 0.0;      // ∂v̄/∂r, (m/s)/m
  double elasticity_range = 0.0;
  double elasticity_latency = 0.0;
  double elasticity_accel = 0.0;
  double elasticity_radius = 0.0;
};
SpeedSensitivity speed_sensitivity(const Perception& perception, const Agility& agility);

// Fig. C.5: the change of v̄ in % when one parameter is changed by change_pct % (−100 … +100 in
// the figure) and the others are held at the operating point.
enum class SpeedParameter { Range, Latency, Accel, Radius };
double speed_change_pct(const Perception& perception, const Agility& agility, SpeedParameter parameter,
                        double change_pct);

// Sec. C.8, several obstacles on the path, at positions along the direction of
// motion (any origin) with their own r. The thesis' conservative analysis: every obstacle takes
// the largest r (assumption i), and the next manoeuvre starts only once the robot has passed the
// previous obstacle, so the longitudinal gap g to it must leave the avoidance time: g / v ≥ t_s
// (assumption ii, zero latency: the next obstacle is already seen). Each obstacle also enters
// the sensing range at s, hence
//   v̄ = min( s / (τ + t_s(r_max)), min_i g_i / t_s(r_max) ).
// Obstacles at one position are one avoidance (the model has no lateral layout).
struct PathObstacle {
  double position_m = 0.0;  // along e_1
  double radius_m = 0.75;   // r of this obstacle
};
struct PathSpeed {
  double speed_mps = 0.0;       // +inf without obstacles
  double radius_m = 0.0;        // the r every obstacle was given (the largest)
  int limiting_index = -1;      // the obstacle whose constraint is the minimum
  bool spacing_limited = false; // true: the gap before it, not the sensing range, limits
};
PathSpeed max_speed_through(std::span<const PathObstacle> obstacles, const Perception& perception, double accel_mps2);
// The same evaluation as the thesis describes it, obstacle after obstacle in order of position:
// each manoeuvre starts at the later of detection + τ and passing the previous obstacle, and must
// end before contact. max_speed_through is its closed form; the tests hold them together.
bool avoids_all(std::span<const PathObstacle> obstacles, const Perception& perception, double accel_mps2,
                double speed_mps);

// C.9.1: a camera of horizontal field of view α over q pixels (angular resolution θ = α / q).
struct ImageGeometry {
  double fov_rad = 0.0;       // α
  double resolution_px = 0.0; // q
};
// C.10: s_M = r_o / (2 tan(Nθ/2)), where an obstacle of (full) size r_o spans N pixels. C.9.1
// measures r_o across (φ = 2 atan(r_o / 2d)), unlike C.12's r_o, which is a half-width.
double mono_sensing_range_m(double obstacle_size_m, double pixels_needed_px, const ImageGeometry& image);
// C.11.1: an event camera by (C.10) with N = 10 Δu — the obstacle must span an order of magnitude
// more pixels than its edge moves to fire an event.
double event_sensing_range_m(double obstacle_size_m, double event_shift_px, const ImageGeometry& image);

// C.10.1: depth d = f b / l with the error ε_D = d² ε_P / (b f); the range is where ε_D reaches the
// fraction k of d.
struct StereoRig {
  double focal_px = 0.0;            // f
  double baseline_m = 0.0;          // b
  double disparity_error_px = 1.0;  // ε_P
};
// C.11: s_S = k f b / ε_P.
double stereo_sensing_range_m(const StereoRig& rig, double depth_error_fraction);

struct LatencyBounds {
  double lower_s = 0.0;
  double upper_s = 0.0;
};
// C.9.2: a frame camera that needs n frames (the thesis: 2) has, with no processing time, at least
// (n − 1) t_f + t_E + t_T (the obstacle appears at a trigger; the n-th frame is exposed and
// transferred) and, processing in real time, at most n t_f (the result is in before frame n + 1).
// n other than 2 is our generalization.
struct FrameTiming {
  double frame_period_s = 0.0;  // t_f
  double exposure_s = 0.0;      // t_E, in [0, t_f]
  double transfer_s = 0.0;      // t_T, in [0, t_f]
  int frames_needed = 2;        // n
};
LatencyBounds mono_latency_bounds(const FrameTiming& timing);
// C.10.2: a stereo pair detects from one measurement, so at best one frame period; the worst case
// is a datasheet's figure (0.07 s in the case study).
LatencyBounds stereo_latency_bounds(double frame_rate_hz, double datasheet_latency_s);

// C.11.2: an event camera of focal length f ahead of an obstacle whose edge is r_o off the optical
// axis (C.12: u = f r_o / d); the edge fires once its image moved by Δu.
struct EventCamera {
  double focal_px = 0.0;             // f, px
  double obstacle_radius_m = 0.5;    // r_o of C.12
  double event_shift_px = 1.0;       // Δu
};
// C.13: Δd = Δu d² / (f r_o + Δu d), the approach from d that moves the edge by Δu.
double event_approach_m(double distance_m, const EventCamera& camera);
// C.14: τ_E = Δd / v̂_1.
double event_latency_s(double distance_m, double speed_mps, const EventCamera& camera);

// The largest speed v with (C.8) s / v − τ(v) ≥ t_s for a latency that depends on the speed: the
// root of g(v) = s / v − τ(v) − t_s, bracketed in (0, s / t_s] (g ≤ 0 there for τ ≥ 0) and
// bisected to 1e-13 relative. Unique when v τ(v) does not decrease with v (a constant latency, an
// event camera: v τ_E = Δd). 0 when g ≤ 0 all the way down; +inf when nothing bounds the speed.
template <class LatencyOfSpeed>
double solve_max_speed_mps(double range_m, const Agility& agility, const LatencyOfSpeed& latency_s_at);

// C.4.2's event-camera procedure: the obstacle enters the range at d = s, its latency is (C.14)
// there, and (C.9) with that latency is solved for v̂_1; processing_latency_s is added to τ_E (the
// thesis neglects it: 0). With d = s this has the closed form v = (s − Δd(s)) / (t_s + τ_p), which
// the tests hold the root finder to.
struct EventSpeed {
  double speed_mps = 0.0;          // v̄_1
  double latency_s = 0.0;          // τ_E (C.14) at d = s and v̄_1, plus the processing latency
  double approach_m = 0.0;         // Δd (C.13) at d = s
  double time_to_contact_s = 0.0;  // s / v̄_1 (C.3)
  bool feasible = false;           // false: the event fires too late at any speed (Δd ≥ s)
};
EventSpeed event_max_speed(double range_m, const Agility& agility, const EventCamera& camera,
                           double processing_latency_s = 0.0);

namespace detail {
using SpeedResidual = double (*)(double speed_mps, const void* context);
// The bracket-and-bisect of solve_max_speed_mps, on g(v) given as a function pointer and context.
double largest_feasible_speed_mps(double v_start_mps, SpeedResidual g, const void* context);
}  // namespace detail

template <class LatencyOfSpeed>
double solve_max_speed_mps(double range_m, const Agility& agility, const LatencyOfSpeed& latency_s_at) {
  struct Context {
    double range_m, avoidance_time_s;
    const LatencyOfSpeed* latency_s_at;
  } const context{range_m, avoidance_time_s(agility), &latency_s_at};
  const detail::SpeedResidual g = [](double v, const void* c) {
    const auto& x = *static_cast<const Context*>(c);
    return x.range_m / v - (*x.latency_s_at)(v) - x.avoidance_time_s;
  };
  const double v_start = context.avoidance_time_s > 0.0 ? range_m / context.avoidance_time_s : 1.0;
  return detail::largest_feasible_speed_mps(v_start, g, &context);
}

}  // namespace swiftlet::analysis
