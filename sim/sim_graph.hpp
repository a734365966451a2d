// SPDX-License-Identifier: Apache-2.0
// `swiftlet sim`: the flight graph bound to the simulated world — the Simbody plant task behind
// channel-backed drivers, the mission's world (sim kit: targets, cameras, sensors) and its scorer
// observing truth and the mission, and optionally the recorder.
//
//   plant ─imu,pose→ [drivers] → FlightGraph → [MotorSink] → plant
//   plant ─truth→ world's sensors → [frames, range] → FlightGraph
//   FlightGraph → [ServoSink] → plant (the arms, folding missions)
//   plant ─truth→ scorer ←reference,status─ mission
#pragma once
#include <atomic>
#include <memory>
#include <string>
#include <vector>

#include "core/channel.hpp"
#include "core/channel_set.hpp"
#include "core/recorder.hpp"
#include "core/runtime.hpp"
#include "drivers/channel_drivers.hpp"
#include "sim/imu_model.hpp"
#include "sim/missions/sim_kit.hpp"
#include "sim/pose_sensor.hpp"
#include "sim/quadrotor_plant.hpp"
#include "sim/scene_objects_task.hpp"
#include "sim/scorers/scorer_task.hpp"
#include "sim/sim_config.hpp"
#include "sim/sim_vehicle_task.hpp"
#include "tasks/flight_graph.hpp"
#include "tasks/recorder_task.hpp"

namespace swiftlet::sim {

class SimGraph {
 public:
  // `recorder` may be nullptr (no recording); it must be open and outlive the graph.
  SimGraph(const SimConfig& cfg, uint64_t seed, Recorder* recorder);
  ~SimGraph();
  void add_to(RuntimeBase& runtime);
  std::vector<const ChannelBase*> channels() const;
  std::string describe() const;

  std::atomic<bool> stop{false};
  const tasks::FlightGraph& flight() const { return *flight_; }
  // The configuration as the flight graph got it (the world fills in what it defines: the pad's tags).
  const SimConfig& config() const { return cfg_; }
  const ScorerTask& scorer() const { return *scorer_; }
  // The world's summary.json blocks (MissionWorld::summary), null when it has none.
  nlohmann::json world_summary() const;
  const PlantState& plant_state() const { return plant_->state(); }
  const FaultInjector& faults() const { return *faults_; }
  // summary.json `truth`: the true vehicle at the end and its extremes over the run.
  nlohmann::json truth_summary() const;

 private:
  SimConfig cfg_;
  ChannelSet channels_;
  std::unique_ptr<QuadrotorPlant> plant_;
  std::unique_ptr<ImuModel> imu_model_;
  std::unique_ptr<PoseSensor> pose_sensor_;
  std::unique_ptr<FaultInjector> faults_;
  std::unique_ptr<drivers::ChannelImuSource> imu_source_;
  std::unique_ptr<drivers::ChannelPoseSource> pose_source_;
  std::unique_ptr<drivers::ChannelMotorSink> motor_sink_;
  std::unique_ptr<drivers::ChannelServoSink> servo_sink_;
  std::unique_ptr<SimVehicleTask> plant_task_;
  std::unique_ptr<MissionWorld> world_;
  std::unique_ptr<tasks::FlightGraph> flight_;
  std::unique_ptr<ScorerTask> scorer_;
  std::unique_ptr<SceneObjectsTask> scene_objects_task_;
  std::unique_ptr<tasks::RecorderTask> recorder_task_;
};

}  // namespace swiftlet::sim
