// SPDX-License-Identifier: Apache-2.0
// avoidance, on data (App. D.3.2; the Dodge overlay of DESIGN §3): woken by every obstacle
// detection (one per event packet), it locates the detected obstacles in W with the estimate at the
// detection's stamp (D.11), updates the obstacle tracks and their ellipsoids and runs the potential
// field around the mission's set-point (planning::ObstacleAvoidance). While the overlay is on it
// flies the field's velocity command with the position controller at zero position error (a
// velocity controller, D.26), publishing rate/thrust commands on the rate loop's avoidance input,
// which the rate loop prefers while they are fresh; the 100 Hz controller flies the mission
// otherwise. Every update also publishes an AvoidanceStatus (the mission shows the overlay as its
// Dodge mode). events→command latency: from the packet's last event (the detection's flow) to the
// command.
//
// avoidance.method = evade flies the side-step's reference (p, v, a) with the same controller
// instead of a velocity. An injected latency (`perception.added_latency_s`, from
// added_latency_from_s on) holds every detection that long after its stamp before it is used,
// whatever produced it (a DelayLine; overflow drops the oldest, counted). Nothing allocates in
// step().
#pragma once
#include <vector>

#include "core/channel.hpp"
#include "core/delay_line.hpp"
#include "core/histogram.hpp"
#include "core/msg/avoidance_status.hpp"
#include "core/msg/camera.hpp"
#include "core/msg/commands.hpp"
#include "core/msg/obstacle_detection.hpp"
#include "core/msg/reference.hpp"
#include "core/msg/time.hpp"
#include "core/msg/state_estimate.hpp"
#include "core/publisher.hpp"
#include "core/recorder.hpp"
#include "core/task.hpp"
#include "pipelines/control/position_controller.hpp"
#include "pipelines/estimation/estimate_history.hpp"
#include "pipelines/planning/obstacle_avoidance.hpp"

namespace swiftlet::tasks {

// The injected latency: from from_ns on, detections are used added_ns after their stamp.
struct DetectionDelay {
  int64_t added_ns = 0;
  int64_t from_ns = 0;
};

class AvoidanceTask final : public Task {
 public:
  struct Inputs {
    Channel<msg::ObstacleDetection>& detections;
    Channel<msg::StateEstimate>& estimate;
    Channel<msg::ReferenceSegment>& reference;
  };
  struct Outputs {
    Channel<msg::RateThrustCommand>& command;            // the rate loop's avoidance input
    std::vector<Channel<msg::AvoidanceStatus>*> status;  // the mission, observers
  };
  struct Stats {
    uint64_t detections = 0;
    uint64_t no_estimate = 0;  // detections without an estimate within kMaxEstimateAge of their stamp
    uint64_t obstacles = 0;    // located obstacles handed to the tracker
    uint64_t commands = 0;     // rate commands published (overlay on)
    uint64_t activations = 0;  // times the overlay switched on
    uint64_t evasions = 0;     // evade: side-steps started
    uint64_t delayed = 0;        // detections held for the injected latency
    uint64_t delay_dropped = 0;  // the delay line was full: its oldest detection was lost
  };
  using Delay = DetectionDelay;
  static constexpr size_t kMaxHeld = 1024;  // 0.5 s of detections at 2 kHz
  // cameras[i]: the event camera whose detections carry camera id i (for its mounting T_BC).
  AvoidanceTask(const planning::ObstacleAvoidanceParams& params, const control::PositionControllerParams& controller,
                std::span<const msg::CameraDescription> cameras, Inputs in, Outputs out, Histogram& events_to_command_ns,
                Delay delay = {});
  const TaskSpec& spec() const override { return spec_; }
  bool has_input() const override { return !in_.detections.empty(); }
  void step(const Tick& tick) override;
  void record_to(Recorder::Topic<msg::AvoidanceStatus>* status) { status_out_.record_to(status); }
  const Stats& stats() const { return stats_; }

 private:
  // One detection's obstacles located in W (D.11) with the estimate at its stamp.
  struct Located {
    msg::Header header;
    size_t count = 0;
    std::array<planning::ObstacleInW, msg::ObstacleDetection::kMaxObstacles> obstacles{};
  };
  bool locate(const msg::ObstacleDetection& d, Located& out);

  TaskSpec spec_{.name = "avoidance", .trigger = OnData{}, .priority = 84};
  planning::ObstacleAvoidance avoidance_;
  control::PositionControllerParams controller_;
  std::array<Eigen::Isometry3d, 2> T_BC_;
  Inputs in_;
  Publisher<msg::RateThrustCommand> command_out_;
  Publisher<msg::AvoidanceStatus> status_out_;
  Histogram& latency_;
  estimation::EstimateHistory<32> history_;  // 128 ms at 250 Hz
  static constexpr int64_t kMaxEstimateAge = 20 * kNsPerMs;
  msg::StateEstimate estimate_;
  msg::ReferenceSegment reference_;
  msg::ObstacleDetection detection_;
  Delay delay_;
  Located located_;
  DelayLine<Located> held_;
  bool was_active_ = false;
  const uint16_t stage_avoidance_ = trace_name("avoidance");
  Stats stats_;
};

}  // namespace swiftlet::tasks
