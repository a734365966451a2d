// SPDX-License-Identifier: Apache-2.0
#include "sim/scorers/pampc_scorer_task.hpp"

#include <cmath>

#include "core/msg/reference_sampling.hpp"

namespace swiftlet::sim {

namespace {

double rms(double sum_sq, uint64_t n) { return n > 0 ? std::sqrt(sum_sq / static_cast<double>(n)) : 0.0; }
double frac(uint64_t k, uint64_t n) { return n > 0 ? static_cast<double>(k) / static_cast<double>(n) : 0.0; }

}  // namespace

void PampcScorerTask::score_sample(const msg::StateEstimate& truth) {
  const Eigen::Matrix3d R_WB = truth.q_WB.toRotationMatrix();
  if (upside_down_or_below_ground(truth)) {
    crashed_ = true;
    if (failure_.empty()) failure_ = kCrashedReason;
  }
  if (status_.current().mode != msg::MissionMode::Track) return;
  PampcScore& s = score_;
  ++s.samples;
  const msg::ReferenceState r = msg::sample(reference_.current(), truth.header.stamp_ns);
  const double err = (truth.p_WB - r.p_W).norm();
  s.sum_sq_err += err * err;
  s.max_err = std::max(s.max_err, err);
  if (err > setup_.max_deviation_m && failure_.empty()) {
    failure_ = "lost: " + std::to_string(err) + " m off the reference";
  }
  const double speed = truth.v_WB.norm();
  s.sum_speed += speed;
  s.max_speed = std::max(s.max_speed, speed);
  // ZYX Euler pitch: the nose's elevation, whatever the heading (x_B.z = −sin θ).
  s.max_pitch_deg = std::max(s.max_pitch_deg, std::abs(std::asin(std::clamp(-R_WB(2, 0), -1.0, 1.0))) * 180.0 / M_PI);
  s.max_climb_m = std::max(s.max_climb_m, truth.p_WB.z() - r.p_W.z());
  if (reference_.current().has_poi) {
    ++s.poi_samples;
    Eigen::Vector2d px;
    if (sim::landmark_in_view(setup_.camera, truth.p_WB, truth.q_WB, reference_.current().poi_W, setup_.min_depth_m,
                              setup_.world, px)) {
      ++s.poi_visible;
      s.sum_sq_center_px += (px - Eigen::Vector2d(setup_.camera.cx_px, setup_.camera.cy_px)).squaredNorm();
    }
  }
  if (setup_.world.n_landmarks > 0 &&
      !sim::any_landmark_in_view(setup_.camera, truth.p_WB, truth.q_WB, setup_.min_depth_m, setup_.world)) {
    ++s.vio_blind;
  }
}

void PampcScorerTask::step(const Tick& tick) {
  // References and status interleave with truth in time: each truth sample is scored with the
  // newest reference whose segment started, and the newest status stamped, no later than it.
  reference_.begin();
  status_.begin();
  msg::StateEstimate truth;
  while (in_.truth.pop(truth)) {
    const int64_t t = truth.header.stamp_ns;
    reference_.advance_to(t);
    status_.advance_to(t);
    score_sample(truth);
    if (status_.current().done && !done_) {
      done_ = true;
      done_ns_ = t;
    }
  }
  reference_.finish();
  status_.finish();

  if (crashed_ || !failure_.empty() || (done_ && tick.now_ns - done_ns_ >= kNsPerS / 5)) stop_.store(true);
  if (tick.now_ns >= setup_.time_limit_ns && !done_) {
    if (failure_.empty()) failure_ = "time limit reached before the mission ended";
    stop_.store(true);
  }
}

bool PampcScorerTask::success() const {
  return done_ && !crashed_ && failure_.empty() && !(vio_ != nullptr && vio_->vio_stats().track_lost);
}

std::string PampcScorerTask::failure_reason() const {
  if (success()) return "";
  // A lost VIO track comes first: what follows it (drift, a crash) is its consequence.
  if (vio_ != nullptr && vio_->vio_stats().track_lost) {
    const std::string then = failure_.empty() ? "" : ", then " + failure_;
    return "VIO lost track at t=" + std::to_string(ns_to_s(vio_->vio_stats().lost_at_ns)) + " s" + then;
  }
  if (!failure_.empty()) return failure_;
  return "mission did not finish";
}

MetricDocs PampcScorerTask::metric_docs() {
  static constexpr MetricDoc kDocs[] = {
    {"speed_mps", "m/s", "the nominal speed of the reference (circle), else the largest true speed", ""},
    {"poi_visible_frac", "", "share of samples with the point of interest inside the image (and in front of every wall)", "scored samples (1 kHz truth in Track) whose reference has a point of interest"},
    {"poi_center_err_px_rms", "px", "distance of the point of interest from the image centre while visible, RMS, of an `image_size_px` image; null if never visible", "visible samples"},
    {"image_size_px", "px", "the camera's image width and height", ""},
    {"pos_err_rms_m", "m", "true position vs reference, RMS", "scored samples (1 kHz truth in Track)"},
    {"solve_us_p50", "us", "MPC solve time, median (wall clock); null when not flown by the MPC", "MPC solves"},
    {"solve_us_p99", "us", "MPC solve time, 99th percentile (wall clock)", "MPC solves"},
    {"max_pitch_deg", "deg", "largest true pitch while scored", ""},
    {"max_climb_m", "m", "largest height above the reference while scored", ""},
    {"vio_degraded_frac", "", "share of scored samples with the simulated VIO degraded (too few landmarks)", "scored samples"},
    {"vio_track_lost", "", "the simulated VIO lost track", ""},
    {"scored_s", "s", "time scored", ""},
    {"speed_mean_mps", "m/s", "mean true speed while scored", "scored samples"},
    {"speed_max_mps", "m/s", "largest true speed while scored", ""},
    {"pos_err_max_m", "m", "largest true position error while scored", ""},
    {"vio_drift_m", "m", "the simulated VIO's position drift at the end", ""},
    {"vio_max_drift_m", "m", "its largest drift during the flight", ""},
    {"vio_degraded_s", "s", "time the simulated VIO was degraded", ""},
    {"vio_lost_at_s", "s", "when it lost track; null if never", ""},
    {"crashed", "", "upside down or below the ground", ""},
  };
  return kDocs;
}

nlohmann::ordered_json PampcScorerTask::metrics() const {
  const PampcScore& s = score_;
  const auto null = nlohmann::ordered_json(nullptr);
  nlohmann::ordered_json m;
  m["speed_mps"] = setup_.nominal_speed_mps >= 0.0 ? setup_.nominal_speed_mps : s.max_speed;
  m["poi_visible_frac"] = frac(s.poi_visible, s.poi_samples);
  m["poi_center_err_px_rms"] =  // over the visible samples; null if it never was
      s.poi_visible > 0 ? nlohmann::ordered_json(rms(s.sum_sq_center_px, s.poi_visible)) : null;
  m["image_size_px"] = {setup_.camera.width_px, setup_.camera.height_px};  // the error's scale
  m["pos_err_rms_m"] = rms(s.sum_sq_err, s.samples);
  if (mpc_ != nullptr && mpc_->stats().solve_ns.count() > 0) {
    m["solve_us_p50"] = ns_to_us(mpc_->stats().solve_ns.quantile(0.5));
    m["solve_us_p99"] = ns_to_us(mpc_->stats().solve_ns.quantile(0.99));
  } else {
    m["solve_us_p50"] = null;  // not flown by the MPC
    m["solve_us_p99"] = null;
  }
  m["max_pitch_deg"] = s.max_pitch_deg;
  m["max_climb_m"] = s.max_climb_m;
  m["vio_degraded_frac"] = frac(s.vio_blind, s.samples);
  m["vio_track_lost"] = vio_ != nullptr && vio_->vio_stats().track_lost;
  m["scored_s"] = static_cast<double>(s.samples) * 1e-3;
  m["speed_mean_mps"] = s.samples > 0 ? s.sum_speed / static_cast<double>(s.samples) : 0.0;
  m["speed_max_mps"] = s.max_speed;
  m["pos_err_max_m"] = s.max_err;
  if (vio_ != nullptr) {
    const auto& v = vio_->vio_stats();
    m["vio_drift_m"] = v.drift_W.norm();
    m["vio_max_drift_m"] = v.max_drift_m;
    m["vio_degraded_s"] = v.degraded_s;
    m["vio_lost_at_s"] = v.track_lost ? nlohmann::ordered_json(ns_to_s(v.lost_at_ns)) : null;
  }
  m["crashed"] = crashed_;
  return m;
}

}  // namespace swiftlet::sim
