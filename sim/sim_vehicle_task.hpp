// SPDX-License-Identifier: Apache-2.0
// plant, 1 kHz, top priority: applies the newest motor and arm commands, steps the Simbody plant
// by one millisecond, samples the IMU and the VIO-like pose sensor (delivered after its latency)
// and publishes ground truth for the scorer. Injected faults (sim/faults.hpp) act between the
// simulated sensors and motors and the channels to the flight graph. Sensor data leaves through channels that the
// channel-backed drivers (drivers/channel_drivers.hpp) expose to the flight graph.
#pragma once
#include <memory>

#include "core/channel.hpp"
#include "core/recorder.hpp"
#include "core/msg/state_estimate.hpp"
#include "core/task.hpp"
#include "core/msg/time.hpp"
#include "sim/faults.hpp"
#include "sim/imu_model.hpp"
#include "sim/pose_sensor.hpp"
#include "sim/quadrotor_plant.hpp"

namespace swiftlet::sim {

class SimVehicleTask final : public Task {
 public:
  struct Channels {
    Channel<msg::MotorCommand>& motor_in;
    Channel<msg::ArmCommand>& arm_in;
    Channel<msg::ImuSample>& imu_out;
    Channel<msg::PoseMeasurement>& pose_out;
    Channel<msg::StateEstimate>& truth_out;
    Channel<msg::StateEstimate>* truth_sensors_out = nullptr;  // extra truth for world sensors (camera)
  };
  SimVehicleTask(QuadrotorPlant& plant, ImuModel& imu, PoseSensor& pose, FaultInjector& faults, Channels ch)
      : plant_(plant), imu_(imu), pose_(pose), faults_(faults), ch_(ch) {}
  const TaskSpec& spec() const override { return spec_; }
  void step(const Tick& tick) override;
  const PlantState& state() const { return plant_.state(); }
  void record_to(Recorder::Topic<msg::StateEstimate>* truth) { rec_truth_ = truth; }
  // What moves with the plant's free bodies, updated after every step (nullptr: nothing).
  void set_step_hook(PlantStepHook* hook) { hook_ = hook; }
  // What the true vehicle did over the run, whatever the mission (summary.json `truth`): how
  // fast and how tilted it got, and how fast it moved while at the ground (a touch-down's speed).
  struct TruthExtremes {
    double max_speed_mps = 0.0;
    double max_tilt_rad = 0.0;
    double max_ground_speed_mps = 0.0;  // speed while B is within 3 cm of the start height or below
    double max_height_m = 0.0;          // above the start
  };
  const TruthExtremes& extremes() const { return extremes_; }

 private:
  TaskSpec spec_{.name = "plant", .trigger = Periodic{kNsPerMs, 0}, .priority = 99, .world = true};
  QuadrotorPlant& plant_;
  ImuModel& imu_;
  PoseSensor& pose_;
  FaultInjector& faults_;
  Channels ch_;
  msg::MotorCommand motor_;  // the newest command, as the flight graph sent it
  msg::ArmCommand arm_;      // likewise for the arms, once one came
  bool has_arm_ = false;
  TruthExtremes extremes_;
  double start_z_ = 0.0;
  bool started_ = false;
  uint64_t truth_seq_ = 0;
  Recorder::Topic<msg::StateEstimate>* rec_truth_ = nullptr;
  PlantStepHook* hook_ = nullptr;
};

}  // namespace swiftlet::sim
