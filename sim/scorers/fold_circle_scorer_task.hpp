// SPDX-License-Identifier: Apache-2.0
// Scores a `fold_circle` run against ground truth (sim only), 100 Hz: from the start of the laps,
// the largest distance of the true vehicle from the circle (radially and in height) overall and
// while folding, the RMS error against the reference, and how many arm targets the mission set.
// The run succeeds if the mission finished, every transition of the sequence was commanded and
// the vehicle never left kToleranceM of the circle (issue 09: 0.3 m).
#pragma once
#include <array>
#include <atomic>
#include <cmath>
#include <string>

#include <Eigen/Core>

#include "core/channel.hpp"
#include "core/msg/commands.hpp"
#include "core/msg/mission_status.hpp"
#include "core/msg/reference.hpp"
#include "core/msg/state_estimate.hpp"
#include "core/msg/time.hpp"
#include "core/task.hpp"
#include "pipelines/mission/pampc_circle_mission.hpp"
#include "sim/scorers/metric_doc.hpp"
#include "sim/scorers/scorer_task.hpp"

namespace swiftlet::tasks {
class RateLoopTask;
}

namespace swiftlet::sim {

class FoldCircleScorerTask final : public ScorerTask {
 public:
  static constexpr double kToleranceM = 0.3;
  struct Inputs {
    Channel<msg::StateEstimate>& truth;
    Channel<msg::ReferenceSegment>& reference;
    Channel<msg::MissionStatus>& status;
    Channel<msg::ArmCommand>& arm_target;
  };
  // `transitions_expected`: the sequence's folds plus the unfold at the end.
  FoldCircleScorerTask(Inputs in, const mission::PampcCircleParams& circle, const std::array<double, 4>& initial_rad,
                       int transitions_expected, int64_t time_limit_ns, std::atomic<bool>& stop,
                       const tasks::RateLoopTask* rate_loop)
      : in_(in), circle_(circle), target_(initial_rad), transitions_expected_(transitions_expected),
        time_limit_ns_(time_limit_ns), stop_(stop), rate_loop_(rate_loop) {}
  const TaskSpec& spec() const override { return spec_; }
  void step(const Tick& tick) override;
  bool success() const override;
  std::string failure_reason() const override;
  nlohmann::ordered_json metrics() const override;
  static MetricDocs metric_docs();

 private:
  TaskSpec spec_{.name = "scorer", .trigger = Periodic{10 * kNsPerMs, 0}, .priority = 10, .world = true};
  Inputs in_;
  mission::PampcCircleParams circle_;
  std::array<double, 4> target_;
  int transitions_ = 0;
  int transitions_expected_;
  int64_t time_limit_ns_;
  std::atomic<bool>& stop_;
  const tasks::RateLoopTask* rate_loop_;
  RunEnd end_;
  bool laps_begun_ = false;
  double dev_max_ = 0.0, dev_fold_max_ = 0.0;
  double sum_sq_ = 0.0;
  uint64_t n_ = 0;
  ReferenceReplay reference_{in_.reference};
  msg::MissionStatus status_;
};

}  // namespace swiftlet::sim
