// SPDX-License-Identifier: Apache-2.0
// The flight graph proper — what flies the vehicle, the same in simulation, replay and onboard:
//
//   ImuSource, PoseSource → sensor_io ─imu→ ekf ─estimate→ controller ─rate/thrust→ rate_loop → MotorSink
//                                     └─imu────────────────────────────────────────→ rate_loop
//                                        (or, with an autopilot closing the rates: rate_loop → RateCommandSink)
//                                              ekf ─estimate→ mission ─reference→ controller
//   frames → tag_detector ─pad→ mission (landing);  frames → gap_detector ─pose→ ekf (gap, camera mode)
//   event packets → event_detector ─obstacles→ avoidance ─rate/thrust→ rate_loop (dodge: the overlay)
//                (or external obstacles ────────→ avoidance)
//                                              avoidance ─status→ mission
//                                              mission ─arm target→ rate_loop → ServoSink (folding)
//
// Which optional parts exist is the mission kit's answer (MissionKit::needs), never its name.
// All channels and pipelines are allocated here, once; tasks hold references. The world around it
// (plant + scorer in sim, the log in replay, drivers onboard) binds the driver interfaces and may
// observe the mission's references and modes through extra channels.
#pragma once
#include <array>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "core/channel.hpp"
#include "core/channel_set.hpp"
#include "core/histogram.hpp"
#include "core/recorder.hpp"
#include "core/runtime.hpp"
#include "drivers/interfaces.hpp"
#include "pipelines/mission/commanded_mission.hpp"
#include "pipelines/mission/failsafe_overlay.hpp"
#include "tasks/avoidance_task.hpp"
#include "tasks/controller_task.hpp"
#include "tasks/event_detector_task.hpp"
#include "tasks/mpc_task.hpp"
#include "tasks/ekf_task.hpp"
#include "tasks/gap_detector_task.hpp"
#include "tasks/mission_task.hpp"
#include "tasks/rate_loop_task.hpp"
#include "tasks/sensor_io_task.hpp"
#include "tasks/flight_config.hpp"
#include "tasks/tag_detector_task.hpp"

namespace swiftlet::tasks {

class FlightGraph {
 public:
  struct Bindings {
    drivers::ImuSource& imu;
    drivers::PoseSource& pose;
    // The actuator, exactly one: the motors (our rate loop closes the body rates: sim, a board we
    // drive directly) or an autopilot taking body rates + thrust (PX4 offboard; its rate loop).
    drivers::MotorSink* motors = nullptr;
    drivers::RateCommandSink* rate_commands = nullptr;
    // Optional observers of the mission (e.g. the sim's scorer); nullptr = none.
    Channel<msg::ReferenceSegment>* reference_observer = nullptr;
    Channel<msg::MissionStatus>* status_observer = nullptr;
    // Landing: the down camera's frames, the rangefinder, and an observer of the detections.
    FramePool* frames = nullptr;
    drivers::RangeSource* range = nullptr;
    Channel<msg::TargetDetection>* detection_observer = nullptr;
    // Gap in camera mode: the forward camera's frames (`frames`) and an observer of the gap poses.
    Channel<msg::PoseMeasurement>* gap_pose_observer = nullptr;
    // fold_gap in camera mode: the forward camera's frames (`frames`) and an observer of the gaps seen.
    Channel<msg::GapSighting>* gap_sighting_observer = nullptr;
    // Dodge: the event cameras' packets — [0] alone for the vehicle's mono camera, [0] and [1] for
    // its vertical stereo rig (top, bottom) — and observers of the detections and the avoidance.
    std::array<Channel<msg::EventPacket>*, EventDetectorTask::kMaxCameras> event_packets{};
    Channel<msg::ObstacleDetection>* obstacle_observer = nullptr;
    Channel<msg::AvoidanceStatus>* avoidance_observer = nullptr;
    // Dodge with external detections (`dodge.detector: external`): obstacle detections made
    // outside the graph, in the mono event camera's frame C — the simulator's range-limited
    // oracle, or onboard another detector's — read by the avoidance alone.
    Channel<msg::ObstacleDetection>* obstacle_detections = nullptr;
    // Folding missions: the arms' servos, and an observer of the mission's arm targets.
    drivers::ServoSink* servos = nullptr;
    Channel<msg::ArmCommand>* arm_target_observer = nullptr;
    // Onboard (swiftlet run): the mission waits for the ground station's or the autopilot's go and
    // obeys ground commands (mission::CommandedMission with these parameters); the autopilot's
    // state, the commands, and where the answers go. nullptr: the mission starts by itself (sim).
    const mission::CommandedMissionParams* command_gate = nullptr;
    Channel<msg::AutopilotStatus>* autopilot_status = nullptr;
    Channel<msg::GroundCommand>* ground_commands = nullptr;
    Channel<msg::GroundCommandResult>* command_results = nullptr;
    // Faults injected into the graph's computation (sim `fault.mpc_*`); nullptr: none.
    const ComputeFaults* compute_faults = nullptr;
  };
  // Throws std::runtime_error at start-up if a pipeline cannot be built from the parameters.
  FlightGraph(const FlightConfig& cfg, Bindings bindings, Recorder* recorder);
  ~FlightGraph();

  void add_to(RuntimeBase& runtime);
  std::vector<const ChannelBase*> channels() const;

  Histogram imu_to_motor_ns;       // IMU sample entering sensor_io → motor command written
  Histogram imu_to_estimate_ns;    // … → estimate published by the EKF
  Histogram imu_to_command_ns;     // … → rate/thrust command published by the controller
  Histogram events_to_command_ns;  // event packet's last event → avoidance rate command
  // The pipelines' latency histograms by summary name (latency_us), those that exist in this graph.
  std::map<std::string, const Histogram*> latencies() const;
  const MpcTask* mpc() const { return mpc_.get(); }
  const TagDetectorTask* tag_detector() const { return tag_task_.get(); }
  const GapDetectorTask* gap_detector() const { return gap_task_.get(); }
  const EkfTask& ekf_task() const { return *ekf_task_; }
  const MissionTask& mission_task() const { return *mission_; }
  const EventDetectorTask* event_detector() const { return event_task_.get(); }
  const AvoidanceTask* avoidance() const { return avoidance_task_.get(); }
  // The kit's mission (GapMission, ...), inside the failsafe and, onboard, the command gate.
  const mission::Mission& mission_logic() const { return *mission_logic_; }
  const mission::FailsafeOverlay& failsafe() const { return *failsafe_; }
  // Onboard only (Bindings::command_gate); nullptr in sim and replay.
  const mission::CommandedMission* commanded() const { return commanded_; }
  const RateLoopTask& rate_loop() const { return *rate_loop_; }
  // The event cameras the detector runs on (empty without one).
  const std::vector<msg::CameraDescription>& event_cameras() const { return event_cameras_; }

 private:
  ChannelSet channels_;
  control::RateController rate_controller_;
  estimation::Ekf ekf_;
  std::unique_ptr<mission::Mission> mission_root_;  // what the mission task steps
  const mission::Mission* mission_logic_ = nullptr;
  mission::FailsafeOverlay* failsafe_ = nullptr;
  mission::CommandedMission* commanded_ = nullptr;
  int storm_overruns_ = 5;
  std::unique_ptr<SensorIoTask> sensor_io_;
  std::unique_ptr<RateLoopTask> rate_loop_;
  std::unique_ptr<EkfTask> ekf_task_;
  std::unique_ptr<ControllerTask> controller_;  // one of these two fills the 100 Hz slot
  std::unique_ptr<control::pampc::PampcRti> pampc_;
  std::unique_ptr<MpcTask> mpc_;
  std::unique_ptr<MissionTask> mission_;
  std::unique_ptr<perception::TagDetector> tag_detector_;
  std::unique_ptr<TagDetectorTask> tag_task_;
  std::unique_ptr<perception::GapDetector> gap_detector_;
  std::unique_ptr<GapDetectorTask> gap_task_;
  std::vector<msg::CameraDescription> event_cameras_;
  std::unique_ptr<EventDetectorTask> event_task_;
  std::unique_ptr<AvoidanceTask> avoidance_task_;
};

}  // namespace swiftlet::tasks
