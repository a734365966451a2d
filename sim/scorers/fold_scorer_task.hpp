// SPDX-License-Identifier: Apache-2.0
// Scores a `fold_hover` run against ground truth (sim only), 100 Hz: per morphology of the
// sequence the mean and standard deviation of the absolute position error per axis while it
// holds (after kSettleS of each hold), as Table E.1 reports them; the largest error during the
// folds and unfolds; the end of the run as the hover scorer judges it. The morphology in force
// is the mission's arm target, matched in order against the sequence.
#pragma once
#include <array>
#include <atomic>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/channel.hpp"
#include "core/msg/commands.hpp"
#include "core/msg/mission_status.hpp"
#include "core/msg/reference.hpp"
#include "core/msg/state_estimate.hpp"
#include "core/msg/time.hpp"
#include "core/task.hpp"
#include "pipelines/mission/fold_hover_mission.hpp"
#include "sim/scorers/metric_doc.hpp"
#include "sim/scorers/scorer_task.hpp"

namespace swiftlet::tasks {
class RateLoopTask;
}

namespace swiftlet::sim {

struct AxisErrorStats {
  uint64_t n = 0;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();     // of |e| per axis
  Eigen::Vector3d sum_sq = Eigen::Vector3d::Zero();  // of e² per axis
  void add(const Eigen::Vector3d& e) {
    ++n;
    sum += e.cwiseAbs();
    sum_sq += e.cwiseAbs2();
  }
  Eigen::Vector3d mean_abs() const { return n ? Eigen::Vector3d(sum / static_cast<double>(n)) : Eigen::Vector3d::Zero(); }
  // Of |e|: sqrt(E[e²] - E[|e|]²).
  Eigen::Vector3d std_abs() const;
};

class FoldScorerTask final : public ScorerTask {
 public:
  static constexpr double kSettleS = 2.0;
  struct Inputs {
    Channel<msg::StateEstimate>& truth;
    Channel<msg::ReferenceSegment>& reference;
    Channel<msg::MissionStatus>& status;
    Channel<msg::ArmCommand>& arm_target;
  };
  // `initial_rad`: the arm angles the vehicle starts in; `rate_loop_steps`: the flight graph's
  // rate loop, read for its morphology-step counts after the run.
  FoldScorerTask(Inputs in, std::vector<mission::FoldPhase> phases, const std::array<double, 4>& initial_rad,
                 int64_t time_limit_ns, std::atomic<bool>& stop, const tasks::RateLoopTask* rate_loop);
  const TaskSpec& spec() const override { return spec_; }
  void step(const Tick& tick) override;
  bool success() const override { return end_.finished && !end_.crashed; }
  std::string failure_reason() const override;
  nlohmann::ordered_json metrics() const override;
  static MetricDocs metric_docs();
  const std::vector<AxisErrorStats>& per_phase() const { return per_phase_; }

 private:
  void on_target(const std::array<double, 4>& theta);

  TaskSpec spec_{.name = "scorer", .trigger = Periodic{10 * kNsPerMs, 0}, .priority = 10, .world = true};
  Inputs in_;
  std::vector<mission::FoldPhase> phases_;
  std::vector<AxisErrorStats> per_phase_;
  std::array<double, 4> target_;
  int phase_ = -1;    // the phase whose morphology is the target (-1: the initial one, unscored)
  size_t next_ = 0;   // the first phase not reached yet
  int64_t hold_since_ns_ = -1;
  int64_t time_limit_ns_;
  std::atomic<bool>& stop_;
  const tasks::RateLoopTask* rate_loop_;
  RunEnd end_;
  double transition_max_err_ = 0.0;
  ReferenceReplay reference_{in_.reference};
  msg::MissionStatus status_;
};

}  // namespace swiftlet::sim
