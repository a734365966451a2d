// SPDX-License-Identifier: Apache-2.0
#include "pipelines/mission/fold_gap_mission.hpp"

#include <cmath>

#include <Eigen/Geometry>

#include "core/msg/time.hpp"
#include "pipelines/mission/reference_building.hpp"

namespace swiftlet::mission {

FoldGapMission::FoldGapMission(const FoldGapMissionParams& params, const msg::GapDescription& gap,
                               const msg::VehicleDescription& vehicle, const std::array<double, 4>* forced, End end,
                               Gap source)
    : params_(params), gap_(gap), vehicle_(vehicle), forced_(forced != nullptr), end_(end), source_(source),
      land_({.land_time_s = params.land_time_s}), target_(vehicle.theta_rad) {
  if (forced != nullptr) forced_rad_ = *forced;
  est_.center_W = gap.center_W;
  est_.R_WG = gap.R_WG();
  est_.width_m = gap.width_m;
  est_.height_m = gap.height_m;
}

// A sighting at the approach point (camera mode). The detector's G is defined up to the pattern's
// symmetries: the normal is taken pointing away from the vehicle (as it reports it) and the long
// axis on the side of the first sighting's.
void FoldGapMission::add_sighting(const msg::GapSighting& s) {
  const Eigen::Matrix3d R = s.q_WG.toRotationMatrix();
  Eigen::Vector3d n = R.col(2), x = R.col(0);
  if (n.dot(s.center_W - approach_W_) < 0.0) n = -n;
  if (n_sightings_ > 0 && x.dot(sum_long_) < 0.0) x = -x;
  sum_center_ += s.center_W;
  sum_normal_ += n;
  sum_long_ += x;
  sum_width_ += s.width_m;
  sum_height_ += s.height_m;
  ++n_sightings_;
}

// The measured gap replaces the configured one; false if too few sightings.
bool FoldGapMission::finish_sightings() {
  est_.sightings = n_sightings_;
  if (n_sightings_ < params_.min_sightings) return false;
  const double n = n_sightings_;
  const Eigen::Vector3d z = sum_normal_.normalized();
  const Eigen::Vector3d x = (sum_long_ - sum_long_.dot(z) * z).normalized();
  est_.center_W = sum_center_ / n;
  est_.R_WG.col(0) = x;
  est_.R_WG.col(1) = z.cross(x);
  est_.R_WG.col(2) = z;
  est_.width_m = sum_width_ / n;
  est_.height_m = sum_height_ / n;
  return true;
}

// The passage: along the gap's normal, from the side the vehicle starts on; heading along it
// when the normal is horizontal (a window), kept when it is vertical (a hole in a ceiling).
void FoldGapMission::plan(const Eigen::Vector3d& start_W) {
  const Eigen::Matrix3d& R_WG = est_.R_WG;
  Eigen::Vector3d n = R_WG.col(2);
  const bool horizontal = std::abs(n.z()) >= 0.7;
  if (horizontal && params_.from_above) {
    if (n.z() > 0.0) n = -n;
  } else if (n.dot(est_.center_W - start_W) < 0.0) {
    n = -n;
  }
  approach_W_ = est_.center_W - params_.approach_distance_m * n;
  exit_W_ = est_.center_W + params_.exit_distance_m * n;
  const bool window = !horizontal;
  if (window) yaw_ = std::atan2(n.y(), n.x());
  // Landing spot: below the exit point for a window, beyond the frame's border for a ceiling.
  clear_W_ = exit_W_;
  if (!window) {
    Eigen::Vector3d side = R_WG.col(0);
    side.z() = 0.0;
    side = side.norm() > 1e-6 ? side.normalized() : Eigen::Vector3d::UnitX();
    clear_W_ += (0.5 * est_.width_m + gap_.frame_border_m + params_.clear_m) * side;
  }
}

// Back to above the start and land there (below the approach point may be the gap's frame).
void FoldGapMission::give_up(int64_t t_ns) {
  clear_W_ = start_W_ + Eigen::Vector3d(0, 0, params_.takeoff_height_m);
  ref_ = min_jerk_segment(approach_W_, clear_W_, params_.approach_time_s, yaw_, t_ns);
  phase_ = 1;  // Hover on the way to the landing spot
  clock_.enter(msg::MissionMode::Hover, t_ns);
}

Mission::Output FoldGapMission::step(const Inputs& in, int64_t t_ns) {
  const msg::StateEstimate& x = in.estimate;
  clock_.begin_step();
  const double t_mode = clock_.in_mode_s(t_ns);
  const double traverse_s = 1.875 * (exit_W_ - approach_W_).norm() / params_.traverse_speed_mps;
  switch (clock_.mode()) {
    case msg::MissionMode::Idle:
      ref_ = hold_segment(x.p_WB, yaw_of(x.q_WB), t_ns, false);
      if (idle_.passed(x, t_ns, params_.idle_s)) {
        start_W_ = x.p_WB;
        yaw_ = yaw_of(x.q_WB);
        plan(start_W_);
        ref_ = min_jerk_segment(start_W_, start_W_ + Eigen::Vector3d(0, 0, params_.takeoff_height_m),
                                params_.takeoff_time_s, yaw_of(x.q_WB), t_ns);
        clock_.enter(msg::MissionMode::Takeoff, t_ns);
      }
      break;
    case msg::MissionMode::Takeoff:
      if (t_mode >= params_.takeoff_time_s) {
        planning::AxisState3 from, to;
        from.p = start_W_ + Eigen::Vector3d(0, 0, params_.takeoff_height_m);
        to.p = approach_W_;
        ref_ = min_jerk_segment(from, to, params_.approach_time_s, ref_.yaw1_rad, yaw_, t_ns);
        clock_.enter(msg::MissionMode::GapApproach, t_ns);
      }
      break;
    case msg::MissionMode::GapApproach:
      if (source_ == Gap::Sighted && t_mode >= params_.approach_time_s) {
        for (const msg::GapSighting& s : in.gaps) add_sighting(s);
      }
      if (t_mode >= params_.approach_time_s + params_.settle_s) {
        const Eigen::Vector3d here = approach_W_;
        const double yaw_here = yaw_;
        if (source_ == Gap::Sighted) {
          if (!finish_sightings()) {  // not seen: do not try
            choice_ = {};
            gap_unseen_ = true;
            give_up(t_ns);
            break;
          }
          plan(here);  // through the measured gap
        }
        // At the approach point the gap is in view: what fits it, with the heading it is passed at.
        const control::GapOpening opening{est_.width_m, est_.height_m, est_.R_WG};
        const Eigen::Matrix3d R_WB = Eigen::AngleAxisd(yaw_, Eigen::Vector3d::UnitZ()).toRotationMatrix();
        choice_ = control::select_morphology(vehicle_, vehicle_.theta_rad, opening, R_WB, params_.selection);
        if (forced_) {
          choice_ = {true, "forced", forced_rad_, control::gap_clearance_m(vehicle_, forced_rad_, opening, R_WB)};
        }
        if (!choice_.found) {  // nothing fits: do not try
          give_up(t_ns);
          break;
        }
        target_ = choice_.theta_rad;
        // Onto the measured gap's normal while folding (oracle: already there).
        planning::AxisState3 from, to;
        from.p = here;
        to.p = approach_W_;
        ref_ = min_jerk_segment(from, to, params_.transition_s, yaw_here, unwrap_near(yaw_here, yaw_), t_ns);
        yaw_ = unwrap_near(yaw_here, yaw_);
        clock_.enter(msg::MissionMode::Fold, t_ns);
      }
      break;
    case msg::MissionMode::Fold:
      if (t_mode >= params_.transition_s) {
        ref_ = min_jerk_segment(approach_W_, exit_W_, traverse_s, yaw_, t_ns);
        clock_.enter(msg::MissionMode::GapTraverse, t_ns);
      }
      break;
    case msg::MissionMode::GapTraverse:
      if (t_mode >= traverse_s) {
        ref_ = hold_segment(exit_W_, yaw_, t_ns, true);
        phase_ = 0;
        clock_.enter(msg::MissionMode::Hover, t_ns);
      }
      break;
    case msg::MissionMode::Hover:
      if (phase_ == 0 && t_mode >= params_.settle_s) {
        target_ = vehicle_.theta_rad;
        clock_.enter(msg::MissionMode::Unfold, t_ns);
      } else if (phase_ == 1 && t_mode >= params_.approach_time_s + params_.settle_s) {
        if (end_ == End::Hover) {
          phase_ = 2;  // done: the next leg takes over from here
          break;
        }
        ref_ = land_.begin(clear_W_, start_W_.z(), yaw_, t_ns);
        clock_.enter(msg::MissionMode::Land, t_ns);
      }
      break;
    case msg::MissionMode::Unfold:
      if (t_mode >= params_.transition_s) {
        ref_ = min_jerk_segment(exit_W_, clear_W_, params_.approach_time_s, yaw_, t_ns);
        phase_ = 1;
        clock_.enter(msg::MissionMode::Hover, t_ns);
      }
      break;
    case msg::MissionMode::Land:
      if (land_.step(x, t_ns, ref_)) clock_.enter(msg::MissionMode::Landed, t_ns);
      break;
    default:
      ref_.armed = false;
      break;
  }
  Output out = clock_.output(ref_, clock_.mode() == msg::MissionMode::Landed || phase_ == 2);
  out.commands_arms = true;
  out.arm_target_rad = target_;
  return out;
}

}  // namespace swiftlet::mission
