// SPDX-License-Identifier: Apache-2.0
#include "pipelines/mission/landing_mission.hpp"

#include <algorithm>
#include <cmath>

#include "core/msg/reference_sampling.hpp"
#include "pipelines/mission/reference_building.hpp"

namespace swiftlet::mission {

int lawnmower_rows(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, double spacing) {
  return std::max(1, static_cast<int>(std::floor((hi.y() - lo.y()) / spacing)) + 1);
}

void lawnmower_waypoints(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, double z, double spacing,
                         std::vector<Eigen::Vector3d>& wps) {
  wps.clear();
  const int rows = lawnmower_rows(lo, hi, spacing);
  for (int r = 0; r < rows; ++r) {
    const double y = std::min(lo.y() + r * spacing, hi.y());
    const bool forward = r % 2 == 0;
    wps.emplace_back(forward ? lo.x() : hi.x(), y, z);
    wps.emplace_back(forward ? hi.x() : lo.x(), y, z);
  }
}

LandingMission::LandingMission(const LandingMissionParams& params)
    : params_(params), planner_(params.planner), ekf_(params.platform_ekf) {
  // Exploration rows are fixed by the known area; the height is set at take-off (climb_from
  // refills them in place, without allocating in flight).
  waypoints_.reserve(2 * static_cast<size_t>(lawnmower_rows(params.area_lo_W, params.area_hi_W, params.lawnmower_spacing_m)));
}

void LandingMission::on_detection(const msg::TargetDetection& d) {
  const auto u = ekf_.update(d.p_W, d.header.stamp_ns);
  if (u != estimation::PlatformEkf::Update::Rejected && u != estimation::PlatformEkf::Update::Stale &&
      d.header.stamp_ns >= last_detection_ns_) {
    last_detection_ns_ = d.header.stamp_ns;
    last_detection_W_ = d.p_W;
  }
}

size_t LandingMission::nearest_waypoint(const Eigen::Vector3d& p) const {
  size_t best = 0;
  for (size_t i = 1; i < waypoints_.size(); ++i) {
    if ((waypoints_[i] - p).norm() < (waypoints_[best] - p).norm()) best = i;
  }
  return best;
}

// Rest-to-rest min-jerk to the next lawnmower waypoint (nearest first when (re)entering).
// Rest-to-rest min-jerk at the exploration speed (it peaks at 1.875x its mean speed).
void LandingMission::fly_to(const Eigen::Vector3d& from, const Eigen::Vector3d& to, int64_t t_ns) {
  const double T = std::max(1.5, (to - from).norm() / params_.explore_speed_mps);
  ref_ = min_jerk_segment(from, to, T, yaw_, t_ns);
  segment_end_ns_ = t_ns + s_to_ns(T);
}

void LandingMission::next_waypoint(const Eigen::Vector3d& from, int64_t t_ns) {
  fly_to(from, waypoints_[next_wp_], t_ns);
  next_wp_ = (next_wp_ + 1) % waypoints_.size();
}

// How far the approach still is, in [0, 1]: 1 while far from the pad (beyond approach_far_m) or
// after losing sight of it, 0 once within approach_near_m, linear in between. It sets the aim
// height (exploration height → track_height_m) and the planner's urgency.
double LandingMission::approach(const msg::StateEstimate& x, const estimation::PlatformPrediction& now,
                                int64_t t_ns) const {
  if (unseen_s(t_ns) > params_.climb_after_s) return 1.0;
  const double d = (x.p_WB.head<2>() - now.p_W.head<2>()).norm();
  const double span = std::max(params_.approach_far_m - params_.approach_near_m, 1e-6);
  return std::clamp((d - params_.approach_near_m) / span, 0.0, 1.0);
}

void LandingMission::track(const msg::StateEstimate& x, int64_t t_ns) {
  if (!ekf_.initialized()) {
    // Seen, but not again long enough for the platform EKF to start (a glimpse at the edge of the
    // wide lens, 10 m off): head for the sighting at the exploration height instead of flying on
    // along the exploration row. Usually the next frames initialize the EKF: keep the reference.
    if (unseen_s(t_ns) <= params_.climb_after_s) return;
    const Eigen::Vector3d there(last_detection_W_.x(), last_detection_W_.y(), explore_z_W_);
    const Eigen::Vector3d heading_to = msg::sample(ref_, segment_end_ns_).p_W;
    if ((heading_to - there).head<2>().norm() > 1.0) fly_to(msg::sample(ref_, t_ns).p_W, there, t_ns);
    return;
  }
  const estimation::PlatformPrediction now = ekf_.predict(t_ns);
  const double far = approach(x, now, t_ns);
  const double high = std::max(explore_z_W_ - now.p_W.z(), params_.track_height_m);
  const double h = params_.track_height_m + far * (high - params_.track_height_m);
  const msg::ReferenceState r = msg::sample(ref_, t_ns);
  planning::AxisState3 from;
  from.p = r.p_W;
  from.v = r.v_W;
  from.a = r.a_W;
  const auto target = [&](double tau) {
    const estimation::PlatformPrediction p = ekf_.predict(t_ns + s_to_ns(tau));
    planning::TargetState s;
    s.p = p.p_W + Eigen::Vector3d(0.0, 0.0, h);
    s.v = p.v_W;
    s.a = p.a_W;
    return s;
  };
  const auto fresh = planner_.plan(from, target, nullptr, far);
  if (fresh && (!executing_ || planner_.should_replace(*executing_, *fresh))) {
    executing_ = fresh;
    ref_ = planning::to_segment(fresh->primitive, t_ns, yaw_, yaw_, true);
    ++replans_;
  }
  // Above the pad, matched (F.2.6): time to land.
  const bool above = (x.p_WB.head<2>() - now.p_W.head<2>()).norm() < params_.land_xy_tol_m &&
                     x.p_WB.z() - now.p_W.z() < params_.track_height_m + 0.5;
  const bool matched = (x.v_WB.head<2>() - now.v_W.head<2>()).norm() < params_.land_vel_tol_mps &&
                       ekf_.maneuver_probability() <= params_.land_max_maneuver_prob;
  if (above && matched) {
    if (matched_since_ns_ < 0) matched_since_ns_ = t_ns;
    if (ns_to_s(t_ns - matched_since_ns_) >= params_.land_hold_s) {
      descent_z0_ = std::max(x.p_WB.z() - now.p_W.z(), 0.0);
      clock_.enter(msg::MissionMode::Land, t_ns);
    }
  } else {
    matched_since_ns_ = -1;
  }
}

// The descent reference for the next second: the pad's predicted motion in x, y (quadratic:
// position, velocity, acceleration now), the height above it falling at descent_speed_mps.
void LandingMission::descend(const estimation::PlatformPrediction& p, int64_t t_ns) {
  const double t_land = clock_.in_mode_s(t_ns);
  const double h = descent_z0_ - params_.descent_speed_mps * t_land;
  msg::ReferenceSegment seg;
  seg.header.stamp_ns = t_ns;
  seg.t0_ns = t_ns;
  seg.duration_s = 1.0;
  seg.coeffs.col(0) = p.p_W + Eigen::Vector3d(0.0, 0.0, h);
  seg.coeffs.col(1) = p.v_W + Eigen::Vector3d(0.0, 0.0, -params_.descent_speed_mps);
  seg.coeffs.col(2) = 0.5 * p.a_W;
  seg.yaw0_rad = seg.yaw1_rad = yaw_;
  seg.armed = true;
  ref_ = seg;
}

void LandingMission::climb_from(const Eigen::Vector3d& from_W, double ground_z, double yaw, int64_t t_ns) {
  yaw_ = yaw;
  explore_z_W_ = ground_z + params_.explore_height_m;
  lawnmower_waypoints(params_.area_lo_W, params_.area_hi_W, explore_z_W_, params_.lawnmower_spacing_m, waypoints_);
  const Eigen::Vector3d above(from_W.x(), from_W.y(), explore_z_W_);
  ref_ = min_jerk_segment(from_W, above, params_.takeoff_time_s, yaw_, t_ns);
  clock_.enter(msg::MissionMode::Takeoff, t_ns);
}

LandingMission::Output LandingMission::step(const Inputs& in, int64_t t_ns) {
  for (const msg::TargetDetection& d : in.detections) on_detection(d);
  if (!in.ranges.empty()) range_ = in.ranges.back();
  const msg::StateEstimate& x = in.estimate;
  clock_.begin_step();
  const double t_mode = clock_.in_mode_s(t_ns);
  const bool seen = last_detection_ns_ >= 0;
  switch (clock_.mode()) {
    case msg::MissionMode::Idle:
      ref_ = hold_segment(x.p_WB, yaw_of(x.q_WB), t_ns, false);
      if (idle_.passed(x, t_ns, params_.idle_s)) climb_from(x.p_WB, x.p_WB.z(), yaw_of(x.q_WB), t_ns);
      break;
    case msg::MissionMode::Takeoff:
      if (seen) {
        clock_.enter(msg::MissionMode::Track, t_ns);
      } else if (t_mode >= params_.takeoff_time_s) {
        // Exploration starts at the waypoint nearest to where the climb ended.
        const Eigen::Vector3d here = msg::sample(ref_, t_ns).p_W;
        next_wp_ = nearest_waypoint(here);
        next_waypoint(here, t_ns);
        clock_.enter(msg::MissionMode::Explore, t_ns);
      }
      break;
    case msg::MissionMode::Explore:
      if (seen && unseen_s(t_ns) < params_.lost_s) {
        executing_.reset();
        clock_.enter(msg::MissionMode::Track, t_ns);
        track(x, t_ns);
      } else if (t_ns >= segment_end_ns_) {
        next_waypoint(msg::sample(ref_, t_ns).p_W, t_ns);
      }
      break;
    case msg::MissionMode::Track:
      if (unseen_s(t_ns) > params_.lost_s) {
        // Lost: first search at the exploration height where the platform's prediction puts it
        // by the time the vehicle gets there, then resume the lawnmower from the nearest row end.
        const Eigen::Vector3d here = msg::sample(ref_, t_ns).p_W;
        executing_.reset();
        matched_since_ns_ = -1;
        Eigen::Vector3d search(last_detection_W_.x(), last_detection_W_.y(), explore_z_W_);
        if (ekf_.initialized()) {
          const Eigen::Vector3d now = ekf_.predict(t_ns).p_W;
          const double lead_s = (now - here).head<2>().norm() / params_.explore_speed_mps;
          const Eigen::Vector3d there = ekf_.predict(t_ns + s_to_ns(lead_s)).p_W;
          search = Eigen::Vector3d(there.x(), there.y(), explore_z_W_);
        }
        ekf_.reset();
        last_detection_ns_ = -1;
        fly_to(here, search, t_ns);
        next_wp_ = nearest_waypoint(search);
        clock_.enter(msg::MissionMode::Explore, t_ns);
      } else {
        track(x, t_ns);
      }
      break;
    case msg::MissionMode::Land: {
      const estimation::PlatformPrediction pad = ekf_.predict(t_ns);
      const double above_pad_m = x.p_WB.z() - pad.p_W.z();
      bool off_pad = false;
      if (range_.valid) {
        const Eigen::Vector3d hit_W = x.p_WB - range_.range_m * (x.q_WB * Eigen::Vector3d::UnitZ());
        // A tilted vehicle's beam legitimately reaches past the pad's edge from high up; judge it
        // only while it lands near the vehicle's own footprint.
        const bool beam_below = (hit_W.head<2>() - x.p_WB.head<2>()).norm() < params_.off_pad_beam_offset_m;
        // The beam reached below the pad's surface (tilt-corrected: its hit point's height).
        off_pad = beam_below && hit_W.z() < pad.p_W.z() - params_.off_pad_range_m;
      }
      const bool turning = ekf_.maneuver_probability() > params_.land_max_maneuver_prob;
      if ((unseen_s(t_ns) > params_.land_lost_s && above_pad_m > params_.blind_height_m) || turning || off_pad) {
        // The pad has not been seen for too long to trust its prediction (expected below
        // blind_height_m, where the tags outgrow the view), the last detections say it has started
        // to manoeuvre (at any height: that is what the blind end of the descent cannot follow),
        // or the rangefinder says it is not below: climb back and track.
        executing_.reset();
        matched_since_ns_ = -1;
        clock_.enter(msg::MissionMode::Track, t_ns);
        track(x, t_ns);
        break;
      }
      descend(pad, t_ns);
      // The rangefinder decides (F.2.6); without a valid reading, the estimate above the pad.
      const bool low = range_.valid ? range_.range_m < params_.touchdown_range_m : above_pad_m < params_.touchdown_range_m;
      if (low) {
        ref_ = hold_segment(x.p_WB, yaw_, t_ns, false);
        clock_.enter(msg::MissionMode::Landed, t_ns);
      }
      break;
    }
    default:
      ref_.armed = false;
      break;
  }
  return clock_.output(ref_, clock_.mode() == msg::MissionMode::Landed);
}

}  // namespace swiftlet::mission
