// SPDX-License-Identifier: Apache-2.0
// mpc, 100 Hz (the controller slot when controller.type = pampc): one SQP real-time iteration of
// the perception-aware MPC (control::pampc::PampcRti, App. B.4) per tick. The feedback phase
// turns the newest estimate into the command, which goes out at once; then the preparation
// phase linearizes and solves the QP for the state predicted one tick ahead, with stage
// references sampled from the mission's segment at t + period + k·dt and the mission's point of
// interest. A failed or non-finite preparation is counted and the next tick flies the flatness
// position controller while the MPC restarts from the estimate; over-deadline ticks are counted.
#pragma once
#include "core/channel.hpp"
#include "core/histogram.hpp"
#include "core/msg/commands.hpp"
#include "core/msg/reference.hpp"
#include "core/msg/state_estimate.hpp"
#include "core/recorder.hpp"
#include "core/task.hpp"
#include "tasks/compute_faults.hpp"
#include "tasks/flow_stages.hpp"
#include "tasks/rate_command_output.hpp"
#include "core/msg/time.hpp"
#include "pipelines/control/pampc/pampc_rti.hpp"
#include "pipelines/control/position_controller.hpp"

namespace swiftlet::tasks {

class MpcTask final : public Task {
 public:
  struct Inputs {
    Channel<msg::StateEstimate>& estimate;
    Channel<msg::ReferenceSegment>& reference;
  };
  struct Stats {
    uint64_t solves = 0;          // ticks with an RTI (feedback + preparation)
    uint64_t failures = 0;        // preparations whose QP failed or was non-finite
    uint64_t fallback_ticks = 0;  // ticks flown by the position controller
    uint64_t fallback_entries = 0;  // switches from the MPC to the position controller
    uint64_t non_finite = 0;      // feedback results the solver called fine but were not finite
    uint64_t overruns = 0;        // feedback + preparation longer than the deadline
    uint64_t qp_iterations = 0;   // interior-point iterations, summed over preparations
    Histogram solve_ns;           // feedback + preparation
    Histogram feedback_ns;        // estimate -> command
  };
  MpcTask(control::pampc::PampcRti& mpc, const control::PositionControllerParams& fallback, int64_t deadline_ns,
          Inputs in, Channel<msg::RateThrustCommand>& out, Histogram& imu_to_command_ns);
  const TaskSpec& spec() const override { return spec_; }
  void step(const Tick& tick) override;
  void record_to(Recorder::Topic<msg::RateThrustCommand>* topic) { out_.record_to(topic); }
  const Stats& stats() const { return stats_; }
  // Injected faults (sim); nullptr: none.
  void inject(const ComputeFaults* faults) { faults_ = faults; }

 private:
  // Stage references, point of interest and heading for a horizon starting at t_ns; then prepare.
  bool prepare_for(int64_t t_ns, const control::pampc::StateVec& x0_pred);

  TaskSpec spec_{.name = "mpc", .trigger = Periodic{10 * kNsPerMs, 0}, .priority = 70};
  control::pampc::PampcRti& mpc_;
  control::PositionControllerParams fallback_;
  int64_t deadline_ns_;
  Inputs in_;
  RateCommandOutput out_;
  msg::StateEstimate estimate_;
  msg::ReferenceSegment reference_;
  bool active_ = false;
  bool in_fallback_ = false;
  const ComputeFaults* faults_ = nullptr;
  Stats stats_;
  const uint16_t stage_mpc_ = trace_name("controller");
  const uint16_t stage_superseded_ = trace_name(kStageEstimateSuperseded);
};

}  // namespace swiftlet::tasks
