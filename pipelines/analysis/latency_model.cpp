// SPDX-License-Identifier: Apache-2.0
#include "pipelines/analysis/latency_model.hpp"

#include <algorithm>
#include <limits>

namespace swiftlet::analysis {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
}  // namespace

double time_to_contact_s(double range_m, double speed_mps) { return range_m / speed_mps; }

BangBang bang_bang(const Agility& agility) {
  const double t_hat = std::sqrt(agility.radius_m / agility.accel_mps2);
  return {t_hat, 2.0 * t_hat};
}

double avoidance_time_s(const Agility& agility) { return bang_bang(agility).avoidance_time_s; }

LateralState bang_bang_state(double t_s, const Agility& agility) {
  const double u = agility.accel_mps2;
  const double t_hat = bang_bang(agility).switch_time_s;
  if (t_s <= 0.0) return {};
  if (t_s >= 2.0 * t_hat) return {agility.radius_m, 0.0};  // also the t̂ = 0 limit (ū = ∞)
  if (t_s <= t_hat) return {0.5 * u * t_s * t_s, u * t_s};
  // Decelerating from the switch, where p_2 = u t̂²/2 = r/2 and v_2 = u t̂.
  const double dt = t_s - t_hat;
  return {0.5 * agility.radius_m + u * t_hat * dt - 0.5 * u * dt * dt, u * (t_hat - dt)};
}

bool avoids(const Perception& perception, double speed_mps, const Agility& agility) {
  return time_to_contact_s(perception.range_m, speed_mps) - perception.latency_s >= avoidance_time_s(agility);
}

double max_latency_s(double range_m, double speed_mps, const Agility& agility) {
  return time_to_contact_s(range_m, speed_mps) - avoidance_time_s(agility);
}

double max_speed_mps(const Perception& perception, const Agility& agility) {
  return perception.range_m / (perception.latency_s + avoidance_time_s(agility));
}

SpeedSensitivity speed_sensitivity(const Perception& perception, const Agility& agility) {
  const double s = perception.range_m, r = agility.radius_m, u = agility.accel_mps2;
  const double t_s = avoidance_time_s(agility);
  const double d = perception.latency_s + t_s;
  SpeedSensitivity out;
  out.speed_mps = s / d;
  out.d_range_per_s = 1.0 / d;
  out.d_latency_mps2 = -s / (d * d);
  // dt_s/dū = −√r ū^(−3/2) and dt_s/dr = 1/√(r ū); v̄ depends on both through D only.
  out.d_accel_s = s * std::sqrt(r) * std::pow(u, -1.5) / (d * d);
  out.d_radius_per_s = -s / (d * d * std::sqrt(r * u));
  out.elasticity_range = 1.0;
  out.elasticity_latency = -perception.latency_s / d;
  out.elasticity_accel = 0.5 * t_s / d;
  out.elasticity_radius = -0.5 * t_s / d;
  return out;
}

double speed_change_pct(const Perception& perception, const Agility& agility, SpeedParameter parameter,
                        double change_pct) {
  const double v0 = max_speed_mps(perception, agility);
  const double k = 1.0 + change_pct / 100.0;
  Perception p = perception;
  Agility a = agility;
  switch (parameter) {
    case SpeedParameter::Range: p.range_m *= k; break;
    case SpeedParameter::Latency: p.latency_s *= k; break;
    case SpeedParameter::Accel: a.accel_mps2 *= k; break;
    case SpeedParameter::Radius: a.radius_m *= k; break;
  }
  return 100.0 * (max_speed_mps(p, a) - v0) / v0;
}

PathSpeed max_speed_through(std::span<const PathObstacle> obstacles, const Perception& perception,
                            double accel_mps2) {
  PathSpeed out;
  if (obstacles.empty()) {
    out.speed_mps = kInf;
    return out;
  }
  int nearest = 0;
  for (size_t i = 0; i < obstacles.size(); ++i) {
    out.radius_m = std::max(out.radius_m, obstacles[i].radius_m);
    if (obstacles[i].position_m < obstacles[static_cast<size_t>(nearest)].position_m) nearest = static_cast<int>(i);
  }
  const Agility agility{accel_mps2, out.radius_m};
  const double t_s = avoidance_time_s(agility);
  // Every obstacle enters the sensing range at s: the single-obstacle bound, set by the nearest.
  out.speed_mps = max_speed_mps(perception, agility);
  out.limiting_index = nearest;
  for (size_t i = 0; i < obstacles.size(); ++i) {
    double previous = -kInf;  // the closest position behind obstacle i
    for (const PathObstacle& o : obstacles) {
      if (o.position_m < obstacles[i].position_m) previous = std::max(previous, o.position_m);
    }
    if (previous == -kInf) continue;
    const double v = (obstacles[i].position_m - previous) / t_s;
    if (v < out.speed_mps) {
      out.speed_mps = v;
      out.limiting_index = static_cast<int>(i);
      out.spacing_limited = true;
    }
  }
  return out;
}

bool avoids_all(std::span<const PathObstacle> obstacles, const Perception& perception, double accel_mps2,
                double speed_mps) {
  double radius_m = 0.0;
  for (const PathObstacle& o : obstacles) radius_m = std::max(radius_m, o.radius_m);  // assumption (i)
  const double t_s = avoidance_time_s({accel_mps2, radius_m});
  const double v = speed_mps;
  double passed = -kInf;  // position of the obstacle avoided last
  for (;;) {
    double next = kInf;  // the nearest obstacle beyond the last one, in order of position
    for (const PathObstacle& o : obstacles) {
      if (o.position_m > passed) next = std::min(next, o.position_m);
    }
    if (next == kInf) return true;
    // Times from when the robot is at position 0: it sees the obstacle at next − s, reacts τ later,
    // and is free to swerve again once it has passed the previous one.
    double start_s = (next - perception.range_m) / v + perception.latency_s;
    if (passed != -kInf) start_s = std::max(start_s, passed / v);
    if (start_s + t_s > next / v) return false;
    passed = next;
  }
}

double mono_sensing_range_m(double obstacle_size_m, double pixels_needed_px, const ImageGeometry& image) {
  const double theta = image.fov_rad / image.resolution_px;
  return obstacle_size_m / (2.0 * std::tan(0.5 * pixels_needed_px * theta));
}

double event_sensing_range_m(double obstacle_size_m, double event_shift_px, const ImageGeometry& image) {
  return mono_sensing_range_m(obstacle_size_m, 10.0 * event_shift_px, image);
}

double stereo_sensing_range_m(const StereoRig& rig, double depth_error_fraction) {
  return depth_error_fraction * rig.focal_px * rig.baseline_m / rig.disparity_error_px;
}

LatencyBounds mono_latency_bounds(const FrameTiming& timing) {
  const double n = timing.frames_needed;
  return {(n - 1.0) * timing.frame_period_s + timing.exposure_s + timing.transfer_s, n * timing.frame_period_s};
}

LatencyBounds stereo_latency_bounds(double frame_rate_hz, double datasheet_latency_s) {
  return {1.0 / frame_rate_hz, datasheet_latency_s};
}

double event_approach_m(double distance_m, const EventCamera& camera) {
  const double du = camera.event_shift_px, d = distance_m;
  return du * d * d / (camera.focal_px * camera.obstacle_radius_m + du * d);
}

double event_latency_s(double distance_m, double speed_mps, const EventCamera& camera) {
  return event_approach_m(distance_m, camera) / speed_mps;
}

EventSpeed event_max_speed(double range_m, const Agility& agility, const EventCamera& camera,
                           double processing_latency_s) {
  EventSpeed out;
  out.approach_m = event_approach_m(range_m, camera);
  out.speed_mps = solve_max_speed_mps(range_m, agility, [&](double v) {
    return event_latency_s(range_m, v, camera) + processing_latency_s;
  });
  out.feasible = out.speed_mps > 0.0;
  if (out.feasible) {
    out.latency_s = event_latency_s(range_m, out.speed_mps, camera) + processing_latency_s;
    out.time_to_contact_s = time_to_contact_s(range_m, out.speed_mps);
  }
  return out;
}

namespace detail {

double largest_feasible_speed_mps(double v_start_mps, SpeedResidual g, const void* context) {
  // Feasible: g ≥ 0 (C.8 holds); a NaN residual counts as infeasible.
  const auto feasible = [&](double v) { return g(v, context) >= 0.0; };
  if (!(v_start_mps > 0.0)) return 0.0;
  double hi = v_start_mps;
  while (feasible(hi)) {  // nothing in the latency bounds the speed below s / t_s: look further
    hi *= 2.0;
    if (hi == kInf) return kInf;
  }
  double lo = hi;
  while (!feasible(lo)) {
    hi = lo;
    lo *= 0.5;
    if (lo == 0.0) return 0.0;  // underflowed: infeasible at every speed
  }
  for (int i = 0; i < 200 && hi - lo > 1e-13 * hi; ++i) {
    const double mid = 0.5 * (lo + hi);
    (feasible(mid) ? lo : hi) = mid;
  }
  return lo;  // the feasible end of the bracket
}

}  // namespace detail

}  // namespace swiftlet::analysis
