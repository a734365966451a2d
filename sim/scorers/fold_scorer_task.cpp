// SPDX-License-Identifier: Apache-2.0
#include "sim/scorers/fold_scorer_task.hpp"

#include <cmath>

#include "core/msg/reference_sampling.hpp"
#include "tasks/rate_loop_task.hpp"

namespace swiftlet::sim {

Eigen::Vector3d AxisErrorStats::std_abs() const {
  if (n == 0) return Eigen::Vector3d::Zero();
  const Eigen::Vector3d m = mean_abs();
  return (sum_sq / static_cast<double>(n) - m.cwiseAbs2()).cwiseMax(0.0).cwiseSqrt();
}

FoldScorerTask::FoldScorerTask(Inputs in, std::vector<mission::FoldPhase> phases, const std::array<double, 4>& initial_rad,
                               int64_t time_limit_ns, std::atomic<bool>& stop, const tasks::RateLoopTask* rate_loop)
    : in_(in), phases_(std::move(phases)), per_phase_(phases_.size()), target_(initial_rad),
      time_limit_ns_(time_limit_ns), stop_(stop), rate_loop_(rate_loop) {
  // A sequence that starts in the initial morphology holds it without a fold.
  if (!phases_.empty() && phases_[0].theta_rad == initial_rad) {
    phase_ = 0;
    next_ = 1;
  }
}

void FoldScorerTask::on_target(const std::array<double, 4>& theta) {
  if (theta == target_) return;
  target_ = theta;
  phase_ = -1;
  for (size_t j = next_; j < phases_.size(); ++j) {
    if (phases_[j].theta_rad == theta) {
      phase_ = static_cast<int>(j);
      next_ = j + 1;
      break;
    }
  }
  hold_since_ns_ = -1;
}

std::string FoldScorerTask::failure_reason() const {
  if (success()) return "";
  return end_.failure_reason.empty() ? "mission did not finish" : end_.failure_reason;
}

MetricDocs FoldScorerTask::metric_docs() {
  static constexpr MetricDoc kDocs[] = {
      {"morphologies", "", "the sequence flown, in order (fold_hover.sequence)", ""},
      {"pos_err_mean_m", "m", "per morphology: mean absolute position error per axis [x, y, z] while it holds (Table E.1's mu)",
       "truth samples (1 kHz) of its hold, from 2 s after it began"},
      {"pos_err_std_m", "m", "per morphology: standard deviation of the absolute position error per axis (Table E.1's sigma)",
       "as pos_err_mean_m"},
      {"hold_samples", "", "per morphology: truth samples scored", ""},
      {"theta_deg", "deg", "per morphology: its arm angles theta_1..4 (E.2)", ""},
      {"transition_max_err_m", "m", "largest true position error while folding or unfolding", ""},
      {"morph_steps", "", "transition steps at which the rate loop re-solved model, gains and allocation (E.3.2)", ""},
      {"morph_rejected", "", "transition steps the controller refused (it kept its previous model)", ""},
      {"collided", "", "an arm or propeller hit an obstacle (fold_hover has none)", ""},
      {"finished", "", "the mission reported done", ""},
      {"crashed", "", "upside down or below the ground", ""},
  };
  return kDocs;
}

nlohmann::ordered_json FoldScorerTask::metrics() const {
  nlohmann::ordered_json names = nlohmann::ordered_json::array(), mean = nlohmann::ordered_json::object(),
                         sd = nlohmann::ordered_json::object(), samples = nlohmann::ordered_json::object(),
                         theta = nlohmann::ordered_json::object();
  for (size_t k = 0; k < phases_.size(); ++k) {
    // A name the sequence repeats gets its place: "X", "X#2".
    std::string key = phases_[k].name;
    int seen = 0;
    for (size_t j = 0; j < k; ++j) seen += phases_[j].name == phases_[k].name;
    if (seen > 0) key.append(1, '#').append(std::to_string(seen + 1));
    names.push_back(key);
    const Eigen::Vector3d m = per_phase_[k].mean_abs(), s = per_phase_[k].std_abs();
    mean[key] = {m.x(), m.y(), m.z()};
    sd[key] = {s.x(), s.y(), s.z()};
    samples[key] = per_phase_[k].n;
    nlohmann::ordered_json deg = nlohmann::ordered_json::array();
    for (double t : phases_[k].theta_rad) deg.push_back(t * 180.0 / 3.14159265358979323846);
    theta[key] = deg;
  }
  return {{"morphologies", names},
          {"pos_err_mean_m", mean},
          {"pos_err_std_m", sd},
          {"hold_samples", samples},
          {"theta_deg", theta},
          {"transition_max_err_m", transition_max_err_},
          {"morph_steps", rate_loop_ != nullptr ? rate_loop_->morph_steps() : 0},
          {"morph_rejected", rate_loop_ != nullptr ? rate_loop_->morph_rejected() : 0},
          {"collided", false},
          {"finished", end_.finished},
          {"crashed", end_.crashed}};
}

void FoldScorerTask::step(const Tick& tick) {
  in_.status.pop_latest(status_);
  msg::ArmCommand arms;
  while (in_.arm_target.pop(arms)) on_target(arms.theta_rad);
  reference_.begin();
  msg::StateEstimate truth;
  while (in_.truth.pop(truth)) {
    reference_.advance_to(truth.header.stamp_ns);
    end_.observe(truth);
    const Eigen::Vector3d e = truth.p_WB - msg::sample(reference_.current(), truth.header.stamp_ns).p_W;
    const int64_t t = truth.header.stamp_ns;
    if (status_.mode == msg::MissionMode::Fold || status_.mode == msg::MissionMode::Unfold) {
      transition_max_err_ = std::max(transition_max_err_, e.norm());
      hold_since_ns_ = -1;
    } else if (status_.mode == msg::MissionMode::Hover && phase_ >= 0) {
      if (hold_since_ns_ < 0) hold_since_ns_ = t;
      if (ns_to_s(t - hold_since_ns_) >= kSettleS) per_phase_[static_cast<size_t>(phase_)].add(e);
    } else {
      hold_since_ns_ = -1;
    }
  }
  reference_.finish();
  end_.step(status_.done, tick.now_ns, time_limit_ns_, stop_);
}

}  // namespace swiftlet::sim
