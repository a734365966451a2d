// SPDX-License-Identifier: Apache-2.0
// Scores a `dodge` run at the pillar (sim only; App. C's closed-loop validation), 100 Hz, lowest
// priority: on every 1 kHz truth sample whether the vehicle's square overlaps the pillar (the hit
// of Sec. C.2.1) and the smallest gap; when the pillar came within the sensing range s of the
// vehicle's front and at what speed; the reaction time from then to the avoidance's overlay
// switching on (App. C's τ as flown: the graph's own latency plus any added one); and the model's
// safe speed (C.9) for that τ, s, the side-step's ū and r = r_o + r_v (head-on), so one run
// compares itself with the model. Ends the run as the other hover-like scorers (RunEnd).
#pragma once
#include <atomic>
#include <string>

#include "core/channel.hpp"
#include "core/msg/avoidance_status.hpp"
#include "core/msg/mission_status.hpp"
#include "core/msg/state_estimate.hpp"
#include "core/msg/time.hpp"
#include "core/task.hpp"
#include "sim/pillar.hpp"
#include "sim/scorers/metric_doc.hpp"
#include "sim/scorers/scorer_task.hpp"

namespace swiftlet::sim {

class PillarScorerTask final : public ScorerTask {
 public:
  struct Inputs {
    Channel<msg::StateEstimate>& truth;
    Channel<msg::MissionStatus>& status;
    Channel<msg::AvoidanceStatus>* avoidance;  // observer of the avoidance's reports; null: no avoidance
  };
  // accel_mps2: the side-step's ū (avoidance.evade, completed).
  PillarScorerTask(Inputs in, const PillarParams& pillar, double accel_mps2, int64_t time_limit_ns,
                   std::atomic<bool>& stop);
  const TaskSpec& spec() const override { return spec_; }
  void step(const Tick& tick) override;
  bool success() const override;
  std::string failure_reason() const override;
  nlohmann::ordered_json metrics() const override;
  static MetricDocs metric_docs();

 private:
  TaskSpec spec_{.name = "scorer", .trigger = Periodic{10 * kNsPerMs, 0}, .priority = 10, .world = true};
  Inputs in_;
  PillarParams pillar_;
  double accel_mps2_;
  int64_t time_limit_ns_;
  std::atomic<bool>& stop_;
  msg::MissionStatus status_;
  RunEnd end_;
  bool hit_ = false;
  double min_gap_m_ = 1e9;
  int64_t in_range_ns_ = -1;   // first truth sample with the pillar within s
  double speed_in_range_mps_ = 0.0;
  int64_t reacted_ns_ = -1;    // first active avoidance report at or after in_range_ns_
  int64_t early_reports_ = 0;  // active reports before the pillar was in range (none expected)
  double passing_offset_m_ = -1.0;  // |lateral offset| when the centre passed the pillar's axis
  double prev_dx_m_ = 0.0;
  bool have_prev_ = false;
};

}  // namespace swiftlet::sim
