// SPDX-License-Identifier: Apache-2.0
// Scores a `tour` run against ground truth (sim only), 100 Hz: the gap leg as fold_gap's scorer
// does (the vehicle's extents at the arms' actual angles against the frame), the landing leg as
// landing's (the horizontal distance from the pad centre when the motors stop), and the modes the
// one state machine went through, in order. Success: through the gap without touching it, then
// landed on the moving platform within landing_sim.touchdown_tol_m, no crash.
#pragma once
#include <atomic>
#include <string>
#include <vector>

#include "core/channel.hpp"
#include "core/msg/gap_description.hpp"
#include "core/msg/mission_status.hpp"
#include "core/msg/state_estimate.hpp"
#include "core/msg/target_detection.hpp"
#include "core/msg/time.hpp"
#include "core/task.hpp"
#include "pipelines/mission/tour_mission.hpp"
#include "sim/gap_frame.hpp"
#include "sim/platform_path.hpp"
#include "sim/quadrotor_plant.hpp"
#include "sim/scorers/metric_doc.hpp"
#include "sim/scorers/scorer_task.hpp"

namespace swiftlet::tasks {
class RateLoopTask;
}

namespace swiftlet::sim {

class TourScorerTask final : public ScorerTask {
 public:
  struct Inputs {
    Channel<msg::StateEstimate>& truth;
    Channel<msg::MissionStatus>& status;
    Channel<msg::TargetDetection>& detections;
  };
  struct World {
    const msg::GapDescription& gap;
    const msg::VehicleDescription& vehicle;
    const QuadrotorPlant& plant;
    const PlatformPath& platform;
    double touchdown_tol_m;
  };
  TourScorerTask(Inputs in, World world, const mission::TourMission& mission, int64_t time_limit_ns,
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
  World world_;
  const mission::TourMission& mission_;
  GapCollisionMonitor monitor_;
  int64_t time_limit_ns_;
  std::atomic<bool>& stop_;
  const tasks::RateLoopTask* rate_loop_;
  msg::MissionStatus status_;
  std::vector<msg::MissionMode> modes_;  // in the order entered, repeats kept (Track ⇄ Explore)
  bool crashed_ = false;
  bool timed_out_ = false;
  bool landed_ = false;
  int64_t takeoff_ns_ = -1;
  int64_t landed_ns_ = -1;
  double touchdown_err_m_ = -1.0;
  uint64_t detections_ = 0;
};

}  // namespace swiftlet::sim
