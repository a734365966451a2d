// SPDX-License-Identifier: Apache-2.0
// Scores a `fold_gap` run against ground truth (sim only), 100 Hz: the vehicle's extents at the
// arms' actual angles (control::vehicle_extent_points_B, updated from the plant every step)
// against the gap frame (GapCollisionMonitor), whether it passed, and the morphology the mission
// chose. Success: passed without touching the frame, and landed.
#pragma once
#include <atomic>
#include <string>

#include "core/channel.hpp"
#include "core/msg/gap_description.hpp"
#include "core/msg/mission_status.hpp"
#include "core/msg/state_estimate.hpp"
#include "core/msg/time.hpp"
#include "core/task.hpp"
#include "pipelines/mission/fold_gap_mission.hpp"
#include "sim/gap_frame.hpp"
#include "sim/quadrotor_plant.hpp"
#include "sim/scorers/metric_doc.hpp"
#include "sim/scorers/scorer_task.hpp"

namespace swiftlet::tasks {
class RateLoopTask;
}

namespace swiftlet::sim {

class FoldGapScorerTask final : public ScorerTask {
 public:
  struct Inputs {
    Channel<msg::StateEstimate>& truth;
    Channel<msg::MissionStatus>& status;
  };
  FoldGapScorerTask(Inputs in, const msg::GapDescription& gap, const msg::VehicleDescription& vehicle,
                    const QuadrotorPlant& plant, const mission::FoldGapMission& mission, int64_t time_limit_ns,
                    std::atomic<bool>& stop, const tasks::RateLoopTask* rate_loop);
  const TaskSpec& spec() const override { return spec_; }
  void step(const Tick& tick) override;
  bool success() const override;
  std::string failure_reason() const override;
  nlohmann::ordered_json metrics() const override;
  static MetricDocs metric_docs();

 private:
  TaskSpec spec_{.name = "scorer", .trigger = Periodic{10 * kNsPerMs, 0}, .priority = 10, .world = true};
  Inputs in_;
  msg::GapDescription gap_;
  msg::VehicleDescription vehicle_;
  const QuadrotorPlant& plant_;
  const mission::FoldGapMission& mission_;
  GapCollisionMonitor monitor_;
  int64_t time_limit_ns_;
  std::atomic<bool>& stop_;
  const tasks::RateLoopTask* rate_loop_;
  RunEnd end_;
  bool landed_ = false;
  msg::MissionStatus status_;
};

}  // namespace swiftlet::sim
