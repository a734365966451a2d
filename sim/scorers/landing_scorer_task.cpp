// SPDX-License-Identifier: Apache-2.0
#include "sim/scorers/landing_scorer_task.hpp"

#include <algorithm>
#include <cmath>

namespace swiftlet::sim {

std::string LandingScorerTask::failure_reason() const {
  if (success()) return "";
  if (crashed_) return kCrashedReason;
  if (landed_) return "touched down " + std::to_string(touchdown_err_m_) + " m from the pad centre";
  return timed_out_ ? "time limit reached before landing" : "mission did not finish";
}

MetricDocs LandingScorerTask::metric_docs() {
  static constexpr MetricDoc kDocs[] = {
    {"platform_path", "", "the platform's path: line, circle or figure8", ""},
    {"platform_speed_mps", "m/s", "the platform's speed", ""},
    {"platform_start_W", "m", "the platform's start (x, y) in W after the seeded jitter", ""},
    {"platform_heading_deg", "deg", "the platform's initial heading after the seeded jitter", ""},
    {"landed", "", "touched down on the platform", ""},
    {"touchdown_err_m", "m", "horizontal distance from the pad centre at touch-down; -1 if not landed", ""},
    {"time_to_land_s", "s", "from take-off to touch-down; -1 if not landed", ""},
    {"detection_dropout_frac", "", "share of the down camera's frames while tracking/landing without a pad detection", "`tracking_frames` (`tracking_detections` over it)"},
    {"tracking_frames", "", "camera frames while in Track or Land", ""},
    {"tracking_detections", "", "pad detections while in Track or Land", ""},
    {"crashed", "", "upside down or below the ground", ""},
    {"frames_blacked_out", "", "frames withheld from the detector by `fault.detection_gap_s`", ""},
  };
  return kDocs;
}

nlohmann::ordered_json LandingScorerTask::metrics() const {
  const sim::PlatformParams& p = platform_.params();
  // Whole frames, so the fraction is a ratio of two counts (both reported).
  const int64_t expected = std::llround(ns_to_s(tracking_ns_) * camera_rate_hz_);
  return {{"platform_path", sim::to_string(p.path)},
          {"platform_speed_mps", p.speed_mps},
          {"platform_start_W", {p.start_W.x(), p.start_W.y()}},  // after the seeded jitter
          {"platform_heading_deg", p.heading_deg},
          {"landed", landed_},
          {"touchdown_err_m", touchdown_err_m_},
          {"time_to_land_s", landed_ && takeoff_ns_ >= 0 ? ns_to_s(landed_ns_ - takeoff_ns_) : -1.0},
          {"detection_dropout_frac",
           expected > 0 ? std::clamp(1.0 - static_cast<double>(tracking_detections_) / static_cast<double>(expected), 0.0, 1.0)
                        : 1.0},
          {"tracking_frames", expected},
          {"tracking_detections", tracking_detections_},
          {"crashed", crashed_},
          {"frames_blacked_out", sensors_ != nullptr ? sensors_->frames_blacked_out() : 0}};
}

void LandingScorerTask::step(const Tick& tick) {
  msg::MissionStatus st;
  while (in_.status.pop(st)) status_ = st;
  const bool tracking = status_.mode == msg::MissionMode::Track || status_.mode == msg::MissionMode::Land;
  if (takeoff_ns_ < 0 && status_.mode == msg::MissionMode::Takeoff) takeoff_ns_ = tick.now_ns;
  if (tracking && last_ns_ >= 0) tracking_ns_ += tick.now_ns - last_ns_;
  last_ns_ = tick.now_ns;
  msg::TargetDetection d;
  while (in_.detections.pop(d)) {
    if (tracking) ++tracking_detections_;
  }
  msg::StateEstimate truth;
  bool have_truth = false;
  while (in_.truth.pop(truth)) {
    have_truth = true;
    if (upside_down_or_below_ground(truth)) crashed_ = true;
  }
  if (status_.done && !landed_ && have_truth) {
    landed_ = true;
    landed_ns_ = tick.now_ns;
    const sim::PlatformState pad = platform_.at(ns_to_s(tick.now_ns));
    touchdown_err_m_ = (truth.p_WB.head<2>() - pad.p_W.head<2>()).norm();
  }
  if (landed_ && tick.now_ns - landed_ns_ >= 200 * kNsPerMs) stop_.store(true);
  if (crashed_) stop_.store(true);
  if (tick.now_ns >= time_limit_ns_ && !landed_) {
    timed_out_ = true;
    stop_.store(true);
  }
}

}  // namespace swiftlet::sim
