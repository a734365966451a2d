// SPDX-License-Identifier: Apache-2.0
#include "sim/scorers/gap_scorer_task.hpp"

#include "pipelines/control/vehicle_extents.hpp"

#include <algorithm>
#include <cmath>

#include "core/msg/reference_sampling.hpp"

namespace swiftlet::sim {

GapScorerTask::GapScorerTask(Inputs in, const msg::GapDescription& gap, const msg::VehicleDescription& vehicle,
                             int64_t time_limit_ns, std::atomic<bool>& stop, double camera_rate_hz)
    : in_(in),
      gap_(gap),
      monitor_(gap, control::vehicle_extent_points_B(vehicle, vehicle.theta_rad)),
      time_limit_ns_(time_limit_ns),
      stop_(stop),
      camera_rate_hz_(camera_rate_hz) {}

void GapScorerTask::step(const Tick& tick) {
  reference_.begin();
  status_.begin();
  const Eigen::Vector3d n_W = gap_.R_WG().col(2);
  msg::StateEstimate truth;
  while (in_.truth.pop(truth)) {
    const int64_t t = truth.header.stamp_ns;
    reference_.advance_to(t);
    status_.advance_to(t);
    monitor_.update(truth.p_WB, truth.q_WB);
    truth_history_[truth_next_] = TruthAt{t, truth.p_WB};
    truth_next_ = (truth_next_ + 1) % kTruthHistory;
    const msg::MissionMode mode = status_.current().mode;
    if (mode == msg::MissionMode::GapApproach && approach_from_ns_ < 0) approach_from_ns_ = t;
    if (mode != msg::MissionMode::GapApproach && approach_from_ns_ >= 0 && approach_to_ns_ < 0) approach_to_ns_ = t;
    if ((truth.q_WB * Eigen::Vector3d::UnitZ()).z() < -0.5 && status_.current().mode != msg::MissionMode::GapTraverse) {
      crashed_ = true;  // upside down outside the traverse: lost control
    }
    if (truth.p_WB.z() < -0.5) crashed_ = true;
    if (status_.current().mode == msg::MissionMode::GapTraverse) {
      const msg::ReferenceState r = msg::sample(reference_.current(), t);
      const double side = n_W.dot(r.p_W - gap_.center_W);
      if (prev_ref_side_ && (*prev_ref_side_ < 0.0) != (side < 0.0) && !pos_err_at_gap_m_) {
        pos_err_at_gap_m_ = (truth.p_WB - r.p_W).norm();
        vel_err_at_gap_mps_ = (truth.v_WB - r.v_W).norm();
      }
      prev_ref_side_ = side;
    }
    if (status_.current().mode == msg::MissionMode::Recover) saw_recover_ = true;
    if (saw_recover_ && status_.current().mode == msg::MissionMode::Hover && truth.v_WB.norm() < 0.3 &&
        (truth.q_WB * Eigen::Vector3d::UnitZ()).z() > 0.95) {
      recovered_ = true;
    }
    if (status_.current().done && !done_) {
      done_ = true;
      done_ns_ = t;
    }
  }
  reference_.finish();
  status_.finish();
  msg::PoseMeasurement z;
  while (in_.gap_pose != nullptr && in_.gap_pose->pop(z)) {
    const int64_t t = z.header.stamp_ns;
    if (approach_from_ns_ >= 0 && t >= approach_from_ns_ && (approach_to_ns_ < 0 || t < approach_to_ns_)) {
      ++approach_detections_;
    }
    for (const TruthAt& h : truth_history_) {
      if (h.t_ns != t) continue;
      pose_err_sum_m_ += (z.p_WB - h.p_WB).norm();
      ++scored_detections_;
      break;
    }
  }

  if (status_.current().mode == msg::MissionMode::Failsafe && failure_.empty()) failure_ = "planner found no feasible plan";
  if (crashed_ && failure_.empty()) failure_ = "crashed";
  if (monitor_.collided() && failure_.empty()) failure_ = "collided with the gap frame";
  if (crashed_ || monitor_.collided() || (done_ && tick.now_ns - done_ns_ >= kNsPerS / 2)) stop_.store(true);
  if (tick.now_ns >= time_limit_ns_ && !done_) {
    if (failure_.empty()) failure_ = "time limit reached before the mission ended";
    stop_.store(true);
  }
}

bool GapScorerTask::success() const {
  return failure_.empty() && done_ && monitor_.passed() && !monitor_.collided() && recovered_ && !crashed_;
}

std::string GapScorerTask::failure_reason() const {
  if (success()) return "";
  if (!failure_.empty()) return failure_;
  if (!monitor_.passed()) return "did not pass through the gap";
  if (!recovered_) return "did not recover to hover after the gap";
  return "mission did not finish";
}

MetricDocs GapScorerTask::metric_docs() {
  static constexpr MetricDoc kDocs[] = {
    {"gap_roll_deg", "deg", "the gap's roll (its inclination about the flight direction)", ""},
    {"gap_pitch_deg", "deg", "the gap's pitch", ""},
    {"pos_err_at_gap_m", "m", "true position vs the traverse reference at the instant the reference crosses the gap plane; null if it never did", ""},
    {"vel_err_at_gap_mps", "m/s", "true velocity vs the traverse reference at the same instant", ""},
    {"min_clearance_m", "m", "smallest distance between propellers/body and the frame; null if never near it", ""},
    {"collided", "", "propellers or body touched the frame", ""},
    {"passed", "", "the vehicle crossed the gap plane inside the opening", ""},
    {"recovered", "", "back in a level hover below 0.3 m/s after Recover", ""},
    {"detection_rate", "", "gap detections per camera frame during the approach; null without camera frames", "`approach_frames` (`approach_detections` over it); the `gap_detector` block counts every frame of the flight"},
    {"approach_frames", "", "camera frames delivered from GapApproach to the traverse", ""},
    {"approach_detections", "", "gap detections during the approach", ""},
    {"pose_err_m_mean", "m", "gap-detector body position vs truth, mean over the approach's detections", "`approach_detections`"},
  };
  return kDocs;
}

nlohmann::ordered_json GapScorerTask::metrics() const {
  const auto opt = [](const std::optional<double>& v) {
    return v ? nlohmann::ordered_json(*v) : nlohmann::ordered_json(nullptr);
  };
  return {{"gap_roll_deg", gap_.roll_deg},
          {"gap_pitch_deg", gap_.pitch_deg},
          {"pos_err_at_gap_m", opt(pos_err_at_gap_m_)},
          {"vel_err_at_gap_mps", opt(vel_err_at_gap_mps_)},
          {"min_clearance_m", monitor_.min_clearance_m() < 1e8 ? nlohmann::ordered_json(monitor_.min_clearance_m())
                                                               : nlohmann::ordered_json(nullptr)},
          {"collided", monitor_.collided()},
          {"passed", monitor_.passed()},
          {"recovered", recovered_},
          {"detection_rate", detection_rate()},  // approach_detections / approach_frames
          {"approach_frames", approach_frames()},
          {"approach_detections", approach_detections_},
          {"pose_err_m_mean", scored_detections_ > 0 ? nlohmann::ordered_json(pose_err_sum_m_ / scored_detections_)
                                                      : nlohmann::ordered_json(nullptr)}};
}

// Frames the camera delivered during the approach (GapApproach up to the traverse), where the
// detections count: the gap_detector block counts every frame of the flight instead.
int64_t GapScorerTask::approach_frames() const {
  if (camera_rate_hz_ <= 0.0 || approach_from_ns_ < 0) return 0;
  const int64_t to = approach_to_ns_ >= 0 ? approach_to_ns_ : approach_from_ns_;
  return std::llround(ns_to_s(to - approach_from_ns_) * camera_rate_hz_);
}

nlohmann::ordered_json GapScorerTask::detection_rate() const {
  const int64_t frames = approach_frames();
  return frames >= 1 ? nlohmann::ordered_json(
                           std::min(1.0, static_cast<double>(approach_detections_) / static_cast<double>(frames)))
                     : nlohmann::ordered_json(nullptr);
}

}  // namespace swiftlet::sim
