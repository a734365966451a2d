// SPDX-License-Identifier: Apache-2.0
#include "pipelines/planning/obstacle_avoidance.hpp"

#include <algorithm>
#include <cmath>

#include "core/msg/gravity.hpp"
#include "core/msg/time.hpp"

namespace swiftlet::planning {

namespace {

// evade's ū where left 0: what the avoidance's tilt limit allows, g tan(max_tilt); its switch lead
// where < 0: half the roll reversal at the rate limit, atan(ū/g) / max_rate.
ObstacleAvoidanceParams completed(ObstacleAvoidanceParams p) {
  if (p.evade.accel_mps2 <= 0.0) p.evade.accel_mps2 = kGravity_mps2 * std::tan(p.max_tilt_rad);
  if (p.evade.switch_lead_s < 0.0) p.evade.switch_lead_s = std::atan(p.evade.accel_mps2 / kGravity_mps2) / p.max_rate_radps;
  return p;
}

}  // namespace

ObstacleAvoidance::ObstacleAvoidance(const ObstacleAvoidanceParams& params)
    : params_(completed(params)), tracker_(params_.tracker), field_(params_.field), evasion_(params_.evade) {}

void ObstacleAvoidance::reset() {
  tracker_.reset();
  field_.reset();
  evasion_.reset();
  shapes_ = {};
  last_force_ns_ = -1;
  last_step_ns_ = -1;
}

ObstacleAvoidance::Shape* ObstacleAvoidance::shape_of(uint32_t id) {
  for (Shape& s : shapes_) {
    if (s.id == id) return &s;
  }
  return nullptr;
}

void ObstacleAvoidance::add_detection(int64_t t_ns, std::span<const ObstacleInW> obstacles) {
  constexpr size_t kMax = estimation::ObstacleTracker::kMaxTracks;
  const size_t n = std::min(obstacles.size(), kMax);
  std::array<Eigen::Vector3d, kMax> centers;
  std::array<int, kMax> track_of{};
  for (size_t j = 0; j < n; ++j) centers[j] = obstacles[j].p_W;
  tracker_.update(t_ns, {centers.data(), n}, {track_of.data(), n});
  used_ += n;
  // Shapes of tracks that no longer exist are free slots (ids are never reused).
  for (Shape& s : shapes_) {
    bool alive = false;
    for (int i = 0; i < tracker_.size(); ++i) alive = alive || tracker_.track(i).id == s.id;
    if (!alive) s.id = 0;
  }
  for (size_t j = 0; j < n; ++j) {
    if (track_of[j] < 0) continue;
    const uint32_t id = tracker_.track(track_of[j]).id;
    Shape* s = shape_of(id);
    if (s == nullptr) s = shape_of(0);  // a free slot exists: there are at most kMaxTracks tracks
    const MveeResult fit = min_volume_ellipsoid(obstacles[j].points_W, params_.ellipsoid);
    if (s == nullptr || !fit.valid) continue;
    s->id = id;
    s->A = fit.ellipsoid.A;
    s->offset_W = fit.ellipsoid.c - obstacles[j].p_W;
  }
}

AvoidanceOutput ObstacleAvoidance::step(const AvoidanceInput& in) {
  AvoidanceOutput out;
  tracker_.prune(in.t_ns);
  int n = 0;
  for (int i = 0; i < tracker_.size(); ++i) {
    const estimation::ObstacleTrack track = tracker_.track(i);
    const Shape* s = shape_of(track.id);
    if (s == nullptr) continue;  // its first fit failed: not an obstacle yet
    Obstacle& o = obstacles_[static_cast<size_t>(n++)];
    // The centre where the filter puts it now (detections are up to a packet old), the shape
    // of its newest points around it.
    o.ellipsoid.c = tracker_.filter(i).predicted_position(in.t_ns) + s->offset_W;
    o.ellipsoid.A = s->A;
    o.v_W = track.v_W;
    o.age_s = ns_to_s(std::max<int64_t>(0, in.t_ns - track.last_seen_ns));
  }
  const double dt_s = last_step_ns_ >= 0 ? ns_to_s(in.t_ns - last_step_ns_) : 0.0;
  last_step_ns_ = in.t_ns;
  out.tracks = n;
  if (params_.method == ObstacleAvoidanceParams::Method::Evade) {
    const EvasionOutput ev = evasion_.step({.t_ns = in.t_ns,
                                            .p_WB = in.p_WB,
                                            .v_WB = in.v_WB,
                                            .heading_W = in.heading_W,
                                            .obstacles = {obstacles_.data(), static_cast<size_t>(n)}});
    out.active = out.has_reference = ev.active;
    out.reference = ev.reference;
    out.v_cmd_W = ev.active ? ev.reference.v_W : in.v_ref_W;
    out.min_eta_m = ev.clearance_m;
    out.evasion_started = ev.started;
    return out;
  }
  out.field = field_.step({.p_WB = in.p_WB,
                           .v_WB = in.v_WB,
                           .heading_W = in.heading_W,
                           .p_goal_W = in.p_ref_W,
                           .obstacles = {obstacles_.data(), static_cast<size_t>(n)}},
                          dt_s);
  out.min_eta_m = 1e9;
  for (int k = 0; k < out.field.n_terms; ++k) {
    const ObstacleTerm& term = out.field.terms[static_cast<size_t>(k)];
    out.min_eta_m = std::min(out.min_eta_m, term.eta_m);
    out.max_force_mps = std::max(out.max_force_mps, term.F_r_W.norm());
  }
  if (out.max_force_mps > params_.min_force_mps) last_force_ns_ = in.t_ns;
  out.active = last_force_ns_ >= 0 && ns_to_s(in.t_ns - last_force_ns_) <= params_.release_s;
  // The overlay adds the field to the set-point's motion (header): v_ref + F_total, within v_max.
  Eigen::Vector3d v = in.v_ref_W + out.field.v_cmd_W;
  const double v_max = params_.field.v_max_mps;
  if (v.norm() > v_max) v *= v_max / v.norm();
  out.v_cmd_W = v;
  return out;
}

}  // namespace swiftlet::planning
