// SPDX-License-Identifier: Apache-2.0
#include "sim/scorers/hover_scorer_task.hpp"

#include "core/msg/reference_sampling.hpp"

namespace swiftlet::sim {

std::string HoverScorerTask::failure_reason() const {
  if (success()) return "";
  return score_.end.failure_reason.empty() ? "mission did not finish" : score_.end.failure_reason;
}

MetricDocs HoverScorerTask::metric_docs() {
  static constexpr MetricDoc kDocs[] = {
    {"pos_err_rms_m", "m", "true position vs the mission's reference while in `scored_mode`, RMS", "`scored_samples`"},
    {"pos_err_max_m", "m", "largest true position error while in `scored_mode`", ""},
    {"scored_samples", "", "truth samples (1 kHz) taken while in `scored_mode`", ""},
    {"scored_mode", "", "the mode scored: Hover (hover), Track (track)", ""},
    {"speed_max_mps", "m/s", "largest true speed while in `scored_mode`", ""},
    {"finished", "", "the mission reported done", ""},
    {"landed", "", "done on the ground (Landed); `track` ends hovering: finished, not landed", ""},
    {"crashed", "", "upside down or below the ground", ""},
  };
  return kDocs;
}

nlohmann::ordered_json HoverScorerTask::metrics() const {
  return {{"pos_err_rms_m", score_.pos_err_rms()},
          {"pos_err_max_m", score_.max_err},
          {"scored_samples", score_.scored_samples},
          {"scored_mode", msg::to_string(scored_mode_)},
          {"speed_max_mps", score_.max_speed},
          {"finished", score_.end.finished},
          {"landed", score_.landed},
          {"crashed", score_.end.crashed}};
}

void HoverScorerTask::step(const Tick& tick) {
  in_.status.pop_latest(status_);
  // References and truth interleave in time; the reference in force is the newest one whose
  // segment started no later than the truth sample (segments are published at 50 Hz).
  reference_.begin();
  msg::StateEstimate truth;
  while (in_.truth.pop(truth)) {
    reference_.advance_to(truth.header.stamp_ns);
    score_.end.observe(truth);
    if (status_.mode == scored_mode_) {
      const double err = (truth.p_WB - msg::sample(reference_.current(), truth.header.stamp_ns).p_W).norm();
      score_.max_speed = std::max(score_.max_speed, truth.v_WB.norm());
      ++score_.scored_samples;
      score_.sum_sq_err += err * err;
      score_.max_err = std::max(score_.max_err, err);
    }
  }
  reference_.finish();

  if (score_.end.step(status_.done, tick.now_ns, time_limit_ns_, stop_)) {
    score_.landed = status_.mode == msg::MissionMode::Landed;
  }
}

}  // namespace swiftlet::sim
