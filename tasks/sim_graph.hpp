// SPDX-License-Identifier: Apache-2.0
// `swiftlet sim`: the flight graph bound to the simulated world — the Simbody plant task behind
// the sim drivers, the scorer observing truth and the mission, and optionally the recorder.
//
//   plant ─imu,pose→ [sim drivers] → FlightGraph → [MotorSink] → plant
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
#include "sim/sim_drivers.hpp"
#include "sim/sim_vehicle_task.hpp"
#include "sim/sim_gap_camera_task.hpp"
#include "sim/sim_landing_sensors_task.hpp"
#include "core/frame_pool.hpp"
#include "tasks/flight_graph.hpp"
#include "tasks/gap_scorer_task.hpp"
#include "tasks/hover_scorer_task.hpp"
#include "tasks/landing_scorer_task.hpp"
#include "tasks/pampc_scorer_task.hpp"
#include "tasks/recorder_task.hpp"
#include "tasks/sim_config.hpp"

namespace swiftlet::tasks {

class SimGraph {
 public:
  // `recorder` may be nullptr (no recording); it must be open and outlive the graph.
  SimGraph(const SimConfig& cfg, uint64_t seed, Recorder* recorder);
  ~SimGraph();
  void add_to(RuntimeBase& runtime);
  std::vector<const ChannelBase*> channels() const;
  std::string describe() const;

  std::atomic<bool> stop{false};
  const FlightGraph& flight() const { return *flight_; }
  const ScorerTask& scorer() const { return *scorer_; }
  const sim::PlantState& plant_state() const { return plant_->state(); }

 private:
  SimConfig cfg_;
  ChannelSet channels_;
  std::unique_ptr<sim::QuadrotorPlant> plant_;
  std::unique_ptr<sim::ImuModel> imu_model_;
  std::unique_ptr<sim::PoseSensor> pose_sensor_;
  std::unique_ptr<sim::SimImuSource> imu_source_;
  std::unique_ptr<sim::SimPoseSource> pose_source_;
  std::unique_ptr<sim::SimMotorSink> motor_sink_;
  std::unique_ptr<sim::SimVehicleTask> plant_task_;
  std::unique_ptr<FlightGraph> flight_;
  std::unique_ptr<ScorerTask> scorer_;
  std::unique_ptr<RecorderTask> recorder_task_;
  // Landing world: the moving pad on textured ground, the down camera and the rangefinder.
  std::unique_ptr<sim::PlatformPath> platform_;
  std::unique_ptr<sim::Scene> scene_;
  std::unique_ptr<sim::CameraRenderer> camera_;
  std::unique_ptr<sim::Rangefinder> rangefinder_;
  std::unique_ptr<FramePool> frames_;
  std::unique_ptr<sim::SimRangeSource> range_source_;
  std::unique_ptr<sim::SimLandingSensorsTask> landing_sensors_;
  std::unique_ptr<sim::SimGapCameraTask> gap_camera_;
};

}  // namespace swiftlet::tasks
