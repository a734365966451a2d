// SPDX-License-Identifier: Apache-2.0
// The flight graph for `swiftlet sim`: which tasks exist and how channels connect them. All
// memory (channels, pipelines, plant) is allocated here, once, before the runtime starts; tasks
// hold references. describe() prints the wiring (README, log header).
//
//   plant ─imu,pose→ [sim drivers] → sensor_io ─imu→ ekf ─estimate→ controller ─rate cmd→ rate_loop
//     ↑                                        └─imu→ rate_loop ←─estimate─┘        ↑      │
//     └────────────────────── motors (MotorSink) ←──────────────────────────────────┴──────┘
//   ekf ─estimate→ mission ─reference→ controller;  plant ─truth→ scorer ←reference,status─ mission
#pragma once
#include <atomic>
#include <memory>
#include <string>
#include <vector>

#include "core/channel.hpp"
#include "core/histogram.hpp"
#include "core/runtime.hpp"
#include "sim/sim_drivers.hpp"
#include "sim/sim_vehicle_task.hpp"
#include "tasks/controller_task.hpp"
#include "tasks/ekf_task.hpp"
#include "tasks/hover_scorer_task.hpp"
#include "tasks/mission_task.hpp"
#include "tasks/rate_loop_task.hpp"
#include "tasks/sensor_io_task.hpp"
#include "tasks/sim_config.hpp"

namespace swiftlet::tasks {

class SimGraph {
 public:
  SimGraph(const SimConfig& cfg, uint64_t seed);
  ~SimGraph();
  void add_to(RuntimeBase& runtime);
  std::vector<const ChannelBase*> channels() const;
  std::string describe() const;

  std::atomic<bool> stop{false};
  Histogram imu_to_motor_ns;
  const HoverScore& score() const { return scorer_->score(); }
  const sim::PlantState& plant_state() const { return plant_->state(); }

 private:
  template <class T>
  Channel<T>& make(const char* name, size_t capacity) {
    auto ch = std::make_unique<Channel<T>>(name, capacity);
    Channel<T>& ref = *ch;
    channels_.push_back(std::move(ch));
    return ref;
  }

  SimConfig cfg_;
  std::vector<std::unique_ptr<ChannelBase>> channels_;
  // Pipelines and sim models (owned; tasks hold references).
  control::RateController rate_controller_;
  estimation::Ekf ekf_;
  std::unique_ptr<sim::QuadrotorPlant> plant_;
  std::unique_ptr<sim::ImuModel> imu_model_;
  std::unique_ptr<sim::PoseSensor> pose_sensor_;
  std::unique_ptr<sim::SimImuSource> imu_source_;
  std::unique_ptr<sim::SimPoseSource> pose_source_;
  std::unique_ptr<sim::SimMotorSink> motor_sink_;
  // Tasks, in the order they are added (priority decides execution order).
  std::unique_ptr<sim::SimVehicleTask> plant_task_;
  std::unique_ptr<SensorIoTask> sensor_io_;
  std::unique_ptr<RateLoopTask> rate_loop_;
  std::unique_ptr<EkfTask> ekf_task_;
  std::unique_ptr<ControllerTask> controller_;
  std::unique_ptr<MissionTask> mission_;
  std::unique_ptr<HoverScorerTask> scorer_;
};

}  // namespace swiftlet::tasks
