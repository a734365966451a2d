// SPDX-License-Identifier: Apache-2.0
// mpc, 100 Hz (the controller slot when controller.type = pampc): one SQP real-time iteration of
// the perception-aware MPC (control::pampc::PampcRti, App. B.4) per tick on the newest estimate,
// with stage references sampled from the mission's segment at t + k·dt. A failed, non-finite or
// over-deadline solve is counted and that tick falls back to the flatness position controller.
#pragma once
#include "core/channel.hpp"
#include "core/histogram.hpp"
#include "core/msg/commands.hpp"
#include "core/msg/reference.hpp"
#include "core/msg/state_estimate.hpp"
#include "core/recorder.hpp"
#include "core/task.hpp"
#include "tasks/rate_command_output.hpp"
#include "core/time.hpp"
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
    uint64_t solves = 0;
    uint64_t failures = 0;   // QP not solved / non-finite
    uint64_t overruns = 0;   // solve longer than the deadline
    Histogram solve_ns;
  };
  MpcTask(control::pampc::PampcRti& mpc, const control::PositionControllerParams& fallback, int64_t deadline_ns,
          Inputs in, Channel<msg::RateThrustCommand>& out, Histogram& imu_to_command_ns);
  const TaskSpec& spec() const override { return spec_; }
  void step(const Tick& tick) override;
  void record_to(Recorder::Topic<msg::RateThrustCommand>* topic) { out_.record_to(topic); }
  const Stats& stats() const { return stats_; }

 private:
  TaskSpec spec_{"mpc", Periodic{10 * kNsPerMs, 0}, 70, -1, 0};
  control::pampc::PampcRti& mpc_;
  control::PositionControllerParams fallback_;
  int64_t deadline_ns_;
  Inputs in_;
  RateCommandOutput out_;
  msg::StateEstimate estimate_;
  msg::ReferenceSegment reference_;
  bool active_ = false;
  Stats stats_;
  const uint16_t stage_mpc_ = trace_name("controller");
};

}  // namespace swiftlet::tasks
