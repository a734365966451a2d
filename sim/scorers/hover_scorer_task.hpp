// SPDX-License-Identifier: Apache-2.0
// Scores a `hover` run against ground truth (sim only), 100 Hz, lowest priority: position error
// of the true vehicle against the mission's reference while in the scored mode (Hover; Track for
// the `track` mission), crash detection, and the end of the run (done, crash or time limit)
// through the stop flag.
#pragma once
#include <atomic>
#include <cmath>
#include <string>

#include "core/channel.hpp"
#include "core/msg/mission_status.hpp"
#include "core/msg/reference.hpp"
#include "core/msg/state_estimate.hpp"
#include "core/task.hpp"
#include "sim/scorers/metric_doc.hpp"
#include "sim/scorers/scorer_task.hpp"
#include "core/msg/time.hpp"

namespace swiftlet::sim {

struct HoverScore {
  uint64_t scored_samples = 0;  // truth samples (1 kHz) taken while in the scored mode
  double sum_sq_err = 0.0;
  double max_err = 0.0;
  double max_speed = 0.0;  // true speed while scored
  RunEnd end;             // finished: the mission reported done (in the air for track)
  bool landed = false;    // ... and done on the ground (Landed)
  double pos_err_rms() const { return scored_samples ? std::sqrt(sum_sq_err / static_cast<double>(scored_samples)) : 0.0; }
};

class HoverScorerTask final : public ScorerTask {
 public:
  struct Inputs {
    Channel<msg::StateEstimate>& truth;
    Channel<msg::ReferenceSegment>& reference;
    Channel<msg::MissionStatus>& status;
  };
  HoverScorerTask(Inputs in, int64_t time_limit_ns, std::atomic<bool>& stop,
                  msg::MissionMode scored_mode = msg::MissionMode::Hover)
      : in_(in), time_limit_ns_(time_limit_ns), stop_(stop), scored_mode_(scored_mode) {}
  const TaskSpec& spec() const override { return spec_; }
  void step(const Tick& tick) override;
  const HoverScore& score() const { return score_; }
  bool success() const override { return score_.end.finished && !score_.end.crashed; }
  std::string failure_reason() const override;
  nlohmann::ordered_json metrics() const override;
  static MetricDocs metric_docs();

 private:
  TaskSpec spec_{.name = "scorer", .trigger = Periodic{10 * kNsPerMs, 0}, .priority = 10, .world = true};
  Inputs in_;
  int64_t time_limit_ns_;
  std::atomic<bool>& stop_;
  msg::MissionMode scored_mode_;
  HoverScore score_;
  ReferenceReplay reference_{in_.reference};
  msg::MissionStatus status_;
};

}  // namespace swiftlet::sim
