// SPDX-License-Identifier: Apache-2.0
#include "sim/scorers/pillar_scorer_task.hpp"

#include <cmath>

#include "pipelines/analysis/latency_model.hpp"

namespace swiftlet::sim {

PillarScorerTask::PillarScorerTask(Inputs in, const PillarParams& pillar, double accel_mps2, int64_t time_limit_ns,
                                   std::atomic<bool>& stop)
    : in_(in), pillar_(pillar), accel_mps2_(accel_mps2), time_limit_ns_(time_limit_ns), stop_(stop) {}

MetricDocs PillarScorerTask::metric_docs() {
  static constexpr MetricDoc kDocs[] = {
    {"pillar_hit", "", "the vehicle's square (half-size `pillar.vehicle_radius_m`) overlapped the pillar", ""},
    {"pillar_min_gap_m", "m", "smallest horizontal gap between the vehicle's square and the pillar (< 0: overlap)", ""},
    {"pillar_seen", "", "the pillar came within the sensing range of the vehicle's front (`pillar.range_m`)", ""},
    {"speed_at_range_mps", "m/s", "the vehicle's true horizontal speed when the pillar came within range", ""},
    {"reaction_s", "s", "from the pillar within range to the avoidance's overlay on: App. C's tau as flown", ""},
    {"passing_offset_m", "m", "lateral offset of the vehicle's centre from the pillar's axis as it passed it", ""},
    {"model_v_bar_mps", "m/s",
     "App. C's safe speed (C.9) for s = `pillar.range_m`, tau = `reaction_s`, the side-step's u and r = r_o + r_v", ""},
    {"early_reactions", "", "active avoidance reports before the pillar was in range (should be 0)", ""},
    {"finished", "", "the mission reported done", ""},
    {"crashed", "", "upside down or below the ground", ""},
  };
  return kDocs;
}

bool PillarScorerTask::success() const { return end_.finished && !end_.crashed && !hit_; }

std::string PillarScorerTask::failure_reason() const {
  if (success()) return "";
  if (!end_.failure_reason.empty()) return end_.failure_reason;
  if (hit_) return "the vehicle hit the pillar";
  return "mission did not finish";
}

nlohmann::ordered_json PillarScorerTask::metrics() const {
  const bool reacted = in_range_ns_ >= 0 && reacted_ns_ >= 0;
  const double tau_s = reacted ? ns_to_s(reacted_ns_ - in_range_ns_) : -1.0;
  const double r_m = pillar_.half_width_m + pillar_.vehicle_radius_m;
  nlohmann::ordered_json m;
  m["pillar_hit"] = hit_;
  m["pillar_min_gap_m"] = min_gap_m_;
  m["pillar_seen"] = in_range_ns_ >= 0;
  m["speed_at_range_mps"] = speed_in_range_mps_;
  m["reaction_s"] = tau_s;
  m["passing_offset_m"] = passing_offset_m_;
  m["model_v_bar_mps"] = reacted ? analysis::max_speed_mps({.range_m = pillar_.range_m, .latency_s = tau_s},
                                                                {.accel_mps2 = accel_mps2_, .radius_m = r_m}) : 0.0;
  m["early_reactions"] = early_reports_;
  m["finished"] = end_.finished;
  m["crashed"] = end_.crashed;
  return m;
}

void PillarScorerTask::step(const Tick& tick) {
  in_.status.pop_latest(status_);
  msg::StateEstimate truth;
  while (in_.truth.pop(truth)) {
    end_.observe(truth);
    const Eigen::Vector3d& p = truth.p_WB;
    if (p.z() < pillar_.height_m + pillar_.vehicle_radius_m) min_gap_m_ = std::min(min_gap_m_, pillar_gap_m(pillar_, p));
    hit_ = hit_ || pillar_hit(pillar_, p);
    if (in_range_ns_ < 0 && pillar_gap_m(pillar_, p) <= pillar_.range_m) {
      in_range_ns_ = truth.header.stamp_ns;
      speed_in_range_mps_ = truth.v_WB.head<2>().norm();
    }
    // Passing: the centre crosses the pillar's axis along x (the line flies along W x).
    const double dx = p.x() - pillar_.p_W_m.x();
    if (have_prev_ && prev_dx_m_ < 0.0 && dx >= 0.0 && passing_offset_m_ < 0.0) {
      passing_offset_m_ = std::abs(p.y() - pillar_.p_W_m.y());
    }
    prev_dx_m_ = dx;
    have_prev_ = true;
  }
  if (in_.avoidance != nullptr) {
    msg::AvoidanceStatus a;
    while (in_.avoidance->pop(a)) {
      if (!a.active) continue;
      if (in_range_ns_ < 0 || a.header.stamp_ns < in_range_ns_) {
        ++early_reports_;
      } else if (reacted_ns_ < 0) {
        reacted_ns_ = a.header.stamp_ns;
      }
    }
  }
  end_.step(status_.done, tick.now_ns, time_limit_ns_, stop_);
}

}  // namespace swiftlet::sim
