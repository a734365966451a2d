// SPDX-License-Identifier: Apache-2.0
#include "sim/scorers/fold_circle_scorer_task.hpp"

#include "core/msg/reference_sampling.hpp"
#include "tasks/rate_loop_task.hpp"

namespace swiftlet::sim {

bool FoldCircleScorerTask::success() const {
  return end_.finished && !end_.crashed && laps_begun_ && dev_max_ <= kToleranceM && transitions_ >= transitions_expected_;
}

std::string FoldCircleScorerTask::failure_reason() const {
  if (success()) return "";
  if (!end_.failure_reason.empty()) return end_.failure_reason;
  if (!end_.finished) return "mission did not finish";
  if (dev_max_ > kToleranceM) return "left the circle by " + std::to_string(dev_max_) + " m (tolerance 0.3 m)";
  return "only " + std::to_string(transitions_) + " of " + std::to_string(transitions_expected_) + " transitions";
}

MetricDocs FoldCircleScorerTask::metric_docs() {
  static constexpr MetricDoc kDocs[] = {
      {"circle_dev_max_m", "m", "largest distance of the true vehicle from the circle (radial and height), from the laps' start", ""},
      {"transition_max_dev_m", "m", "largest distance from the circle while folding or unfolding", ""},
      {"pos_err_rms_m", "m", "true position vs the mission's reference from the laps' start, RMS", "truth samples (1 kHz)"},
      {"transitions", "", "arm targets the mission set (folds, then the unfold)", ""},
      {"transitions_expected", "", "the sequence's folds plus the unfold", ""},
      {"morph_steps", "", "transition steps at which the rate loop re-solved model, gains and allocation (E.3.2)", ""},
      {"morph_rejected", "", "transition steps the controller refused (it kept its previous model)", ""},
      {"collided", "", "an arm or propeller hit an obstacle (fold_circle has none)", ""},
      {"finished", "", "the mission reported done", ""},
      {"crashed", "", "upside down or below the ground", ""},
  };
  return kDocs;
}

nlohmann::ordered_json FoldCircleScorerTask::metrics() const {
  return {{"circle_dev_max_m", dev_max_},
          {"transition_max_dev_m", dev_fold_max_},
          {"pos_err_rms_m", n_ ? std::sqrt(sum_sq_ / static_cast<double>(n_)) : 0.0},
          {"transitions", transitions_},
          {"transitions_expected", transitions_expected_},
          {"morph_steps", rate_loop_ != nullptr ? rate_loop_->morph_steps() : 0},
          {"morph_rejected", rate_loop_ != nullptr ? rate_loop_->morph_rejected() : 0},
          {"collided", false},
          {"finished", end_.finished},
          {"crashed", end_.crashed}};
}

void FoldCircleScorerTask::step(const Tick& tick) {
  in_.status.pop_latest(status_);
  msg::ArmCommand arms;
  while (in_.arm_target.pop(arms)) {
    if (arms.theta_rad != target_) ++transitions_;
    target_ = arms.theta_rad;
  }
  const bool folding = status_.mode == msg::MissionMode::Fold || status_.mode == msg::MissionMode::Unfold;
  laps_begun_ |= status_.mode == msg::MissionMode::Track;
  reference_.begin();
  msg::StateEstimate truth;
  while (in_.truth.pop(truth)) {
    reference_.advance_to(truth.header.stamp_ns);
    end_.observe(truth);
    if (!laps_begun_) continue;
    const double radial = (truth.p_WB.head<2>() - circle_.poi_W.head<2>()).norm() - circle_.radius_m;
    const double dev = std::hypot(radial, truth.p_WB.z() - circle_.height_m);
    dev_max_ = std::max(dev_max_, dev);
    if (folding) dev_fold_max_ = std::max(dev_fold_max_, dev);
    const double e = (truth.p_WB - msg::sample(reference_.current(), truth.header.stamp_ns).p_W).norm();
    sum_sq_ += e * e;
    ++n_;
  }
  reference_.finish();
  end_.step(status_.done, tick.now_ns, time_limit_ns_, stop_);
}

}  // namespace swiftlet::sim
