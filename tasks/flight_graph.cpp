// SPDX-License-Identifier: Apache-2.0
#include "tasks/flight_graph.hpp"

#include <stdexcept>

#include <opencv2/core/utility.hpp>

#include "tasks/mission_kit.hpp"

namespace swiftlet::tasks {

FlightGraph::FlightGraph(const FlightConfig& cfg, Bindings b, Recorder* recorder) {
  const MissionNeeds needs = cfg.kit->needs != nullptr ? cfg.kit->needs(cfg) : MissionNeeds{};
  auto& imu_ekf = channels_.make<msg::ImuSample>("imu->ekf", 64);
  auto& imu_rate = channels_.make<msg::ImuSample>("imu->rate_loop", 16);
  auto& pose_ekf = channels_.make<msg::PoseMeasurement>("pose->ekf", 16);
  auto& est_ctrl = channels_.make<msg::StateEstimate>("ekf->controller", 8);
  auto& est_rate = channels_.make<msg::StateEstimate>("ekf->rate_loop", 8);
  auto& est_mission = channels_.make<msg::StateEstimate>("ekf->mission", 8);
  auto& cmd_rate = channels_.make<msg::RateThrustCommand>("controller->rate_loop", 8);
  auto& ref_ctrl = channels_.make<msg::ReferenceSegment>("mission->controller", 8);
  const bool tags = needs.tag_detector;
  if (tags && b.frames == nullptr) throw std::runtime_error(cfg.mission + ": needs the down camera's frames");
  if (needs.rangefinder && b.range == nullptr) throw std::runtime_error(cfg.mission + ": needs a rangefinder");
  Channel<msg::StateEstimate>* est_tag = tags ? &channels_.make<msg::StateEstimate>("ekf->tag_detector", 32) : nullptr;
  Channel<msg::TargetDetection>* det_mission =
      tags ? &channels_.make<msg::TargetDetection>("tag_detector->mission", 16) : nullptr;
  Channel<msg::RangeSample>* range_mission = needs.rangefinder ? &channels_.make<msg::RangeSample>("range->mission", 32) : nullptr;
  const bool gap_camera = needs.gap_detector;
  const bool sightings = needs.gap_sightings;
  if (gap_camera && sightings) throw std::runtime_error(cfg.mission + ": gap poses for the EKF or gap sightings, not both");
  if ((gap_camera || sightings) && b.frames == nullptr) throw std::runtime_error(cfg.mission + ": needs the forward camera's frames");
  if (sightings && tags) throw std::runtime_error(cfg.mission + ": one camera's frames: tags or gap sightings, not both");
  Channel<msg::StateEstimate>* est_gap = sightings ? &channels_.make<msg::StateEstimate>("ekf->gap_detector", 32) : nullptr;
  Channel<msg::GapSighting>* gap_mission = sightings ? &channels_.make<msg::GapSighting>("gap_detector->mission", 16) : nullptr;
  Channel<msg::PoseMeasurement>* pose_gap =
      gap_camera ? &channels_.make<msg::PoseMeasurement>("gap_detector->ekf", 16) : nullptr;
  Channel<msg::MissionStatus>* status_ekf =
      gap_camera ? &channels_.make<msg::MissionStatus>("mission->ekf.status", 8) : nullptr;
  // Dodge: the event cameras bound decide mono (one) or the stereo rig (two).
  if (needs.event_detector) {
    if (b.event_packets[0] == nullptr) throw std::runtime_error(cfg.mission + ": needs the event camera's packets");
    const msg::EventCameraRig& rig = cfg.vehicle.event_camera;
    event_cameras_ = b.event_packets[1] != nullptr ? std::vector<msg::CameraDescription>{rig.stereo_top, rig.stereo_bottom()}
                                                   : std::vector<msg::CameraDescription>{rig.mono};
  }
  // … or the detections come from outside the graph, in the mono event camera's frame.
  if (needs.external_obstacles) {
    if (needs.event_detector) throw std::runtime_error(cfg.mission + ": obstacle detections from the event detector or external ones, not both");
    if (b.obstacle_detections == nullptr) throw std::runtime_error(cfg.mission + ": needs external obstacle detections");
    event_cameras_ = {cfg.vehicle.event_camera.mono};
  }
  const bool avoid = (needs.event_detector || needs.external_obstacles) && needs.avoidance;
  Channel<msg::ImuSample>* imu_events = needs.event_detector ? &channels_.make<msg::ImuSample>("imu->event_detector", 64) : nullptr;
  Channel<msg::ObstacleDetection>* det_avoid =
      !avoid ? nullptr
      : needs.external_obstacles ? b.obstacle_detections
                                 : &channels_.make<msg::ObstacleDetection>("event_detector->avoidance", 16);
  Channel<msg::StateEstimate>* est_avoid = avoid ? &channels_.make<msg::StateEstimate>("ekf->avoidance", 32) : nullptr;
  Channel<msg::ReferenceSegment>* ref_avoid = avoid ? &channels_.make<msg::ReferenceSegment>("mission->avoidance", 8) : nullptr;
  Channel<msg::RateThrustCommand>* cmd_avoid =
      avoid ? &channels_.make<msg::RateThrustCommand>("avoidance->rate_loop", 8) : nullptr;
  // 64: the 50 Hz mission drains ~20 per step of the ~1 kHz updates.
  Channel<msg::AvoidanceStatus>* status_avoid =
      avoid ? &channels_.make<msg::AvoidanceStatus>("avoidance->mission", 64) : nullptr;

  if (needs.folding && b.servos == nullptr) throw std::runtime_error(cfg.mission + ": needs the arms' servos");
  Channel<msg::ArmCommand>* arms_rate = needs.folding ? &channels_.make<msg::ArmCommand>("mission->rate_loop.arms", 8) : nullptr;

  if (!rate_controller_.init(cfg.vehicle, cfg.rate_controller)) {
    throw std::runtime_error("rate controller: Riccati solve or allocation failed for vehicle '" + cfg.vehicle.name + "'");
  }
  ekf_.init(cfg.ekf);

  SensorIoTask::Outputs io_out{{&imu_ekf, &imu_rate}, {&pose_ekf}, {}};
  if (imu_events != nullptr) io_out.imu.push_back(imu_events);
  if (range_mission != nullptr) io_out.range.push_back(range_mission);
  sensor_io_ = std::make_unique<SensorIoTask>(b.imu, b.pose, std::move(io_out), needs.rangefinder ? b.range : nullptr);
  if ((b.motors == nullptr) == (b.rate_commands == nullptr)) {
    throw std::runtime_error(cfg.mission + ": bind exactly one actuator (motors or an autopilot's rate setpoints)");
  }
  rate_loop_ = std::make_unique<RateLoopTask>(rate_controller_,
                                              RateLoopTask::Inputs{imu_rate, cmd_rate, est_rate, cmd_avoid, arms_rate},
                                              RateLoopTask::Actuator{b.motors, b.rate_commands}, imu_to_motor_ns,
                                              b.servos, cfg.rate_controller.transition);
  std::vector<Channel<msg::StateEstimate>*> est_out{&est_ctrl, &est_rate, &est_mission};
  if (est_tag != nullptr) est_out.push_back(est_tag);
  if (est_avoid != nullptr) est_out.push_back(est_avoid);
  if (est_gap != nullptr) est_out.push_back(est_gap);
  ekf_task_ = std::make_unique<EkfTask>(ekf_, cfg.estimator_health, EkfTask::Inputs{imu_ekf, pose_ekf, pose_gap, status_ekf}, std::move(est_out),
                                        imu_to_estimate_ns);
  const control::PositionControllerParams position = cfg.position_controller_for_vehicle();
  if (position.c_max_mps2 <= position.c_min_mps2) {
    throw std::runtime_error("position_controller.c_max_frac: " + std::to_string(position.c_max_mps2) +
                             " m/s^2 of vehicle '" + cfg.vehicle.name + "' is not above c_min_mps2");
  }
  if (cfg.controller.type == ControllerChoice::Type::Pampc) {
    pampc_ = std::make_unique<control::pampc::PampcRti>();
    const control::pampc::PampcRtiParams mpc = cfg.mpc_for_vehicle();
    if (!pampc_->init(mpc)) throw std::runtime_error("mpc: horizon does not match the compiled solver");
    mpc_ = std::make_unique<MpcTask>(*pampc_, position, s_to_ns(cfg.controller.deadline_ms * 1e-3),
                                     MpcTask::Inputs{est_ctrl, ref_ctrl}, cmd_rate, imu_to_command_ns);
    mpc_->inject(b.compute_faults);
  } else {
    controller_ = std::make_unique<ControllerTask>(position, ControllerTask::Inputs{est_ctrl, ref_ctrl},
                                                   cmd_rate, imu_to_command_ns);
  }
  MissionTask::Outputs mission_out{{&ref_ctrl}, {}};
  if (b.reference_observer != nullptr) mission_out.reference.push_back(b.reference_observer);
  if (b.status_observer != nullptr) mission_out.status.push_back(b.status_observer);
  if (status_ekf != nullptr) mission_out.status.push_back(status_ekf);
  if (ref_avoid != nullptr) mission_out.reference.push_back(ref_avoid);
  if (arms_rate != nullptr) mission_out.arms.push_back(arms_rate);
  if (arms_rate != nullptr && b.arm_target_observer != nullptr) mission_out.arms.push_back(b.arm_target_observer);
  // The mission's logic, outermost first: the command gate (onboard), the failsafe, the kit's.
  std::unique_ptr<mission::Mission> kit_mission = cfg.kit->make(cfg);
  mission_logic_ = kit_mission.get();
  auto failsafe = std::make_unique<mission::FailsafeOverlay>(std::move(kit_mission), cfg.failsafe);
  storm_overruns_ = cfg.failsafe.storm_overruns;
  failsafe_ = failsafe.get();
  mission_root_ = std::move(failsafe);
  if (b.command_gate != nullptr) {
    mission::CommandedMissionParams gate = *b.command_gate;
    gate.can_fold = b.servos != nullptr;
    auto commanded = std::make_unique<mission::CommandedMission>(std::move(mission_root_), gate);
    commanded_ = commanded.get();
    mission_root_ = std::move(commanded);
  }
  mission_out.command_results = b.command_results;
  mission_ = std::make_unique<MissionTask>(*mission_root_, est_mission, mission_out,
                                           MissionTask::SensorInputs{det_mission, range_mission, status_avoid, gap_mission,
                                                                     b.ground_commands, b.autopilot_status});
  if (tags || gap_camera || sightings) {
    // OpenCV runs inline on the detector task's thread, at its priority and inside its frame
    // arena, rather than on a TBB worker pool of ordinary threads competing for the cores.
    cv::setNumThreads(0);
  }
  if (tags) {
    tag_detector_ = std::make_unique<perception::TagDetector>(cfg.tag_detector);
    std::vector<Channel<msg::TargetDetection>*> det_out{det_mission};
    if (b.detection_observer != nullptr) det_out.push_back(b.detection_observer);
    // libapriltag's worker threads would free blocks of the caller's arena: one thread, or the heap.
    const double arena_mb = cfg.tag_detector.nthreads == 1 ? cfg.tag_detector.arena_mb : 0.0;
    tag_task_ = std::make_unique<TagDetectorTask>(*tag_detector_, cfg.tag_pose, cfg.vehicle.camera, *b.frames, *est_tag,
                                                  std::move(det_out), arena_mb);
  }
  if (gap_camera) {
    gap_detector_ = std::make_unique<perception::GapDetector>(cfg.gap_detector, cfg.vehicle.camera, cfg.gap);
    std::vector<Channel<msg::PoseMeasurement>*> gap_out{pose_gap};
    if (b.gap_pose_observer != nullptr) gap_out.push_back(b.gap_pose_observer);
    gap_task_ = std::make_unique<GapDetectorTask>(*gap_detector_, cfg.gap_pose, cfg.vehicle.camera, cfg.gap, *b.frames,
                                                  std::move(gap_out), cfg.gap_detector.arena_mb);
  }
  if (sightings) {
    // The gap's size is what is looked for: only the pattern's margin and band are taken as known.
    perception::GapDetectorParams measuring = cfg.gap_detector;
    measuring.measure_size = true;
    gap_detector_ = std::make_unique<perception::GapDetector>(measuring, cfg.frames_camera(), cfg.gap);
    std::vector<Channel<msg::GapSighting>*> out{gap_mission};
    if (b.gap_sighting_observer != nullptr) out.push_back(b.gap_sighting_observer);
    gap_task_ = std::make_unique<GapDetectorTask>(*gap_detector_, cfg.gap_pose, cfg.frames_camera(), cfg.gap,
                                                  *b.frames, std::vector<Channel<msg::PoseMeasurement>*>{},
                                                  cfg.gap_detector.arena_mb, GapDetectorTask::Sightings{est_gap, std::move(out)});
  }

  if (needs.event_detector) {
    std::vector<Channel<msg::ObstacleDetection>*> det_out;
    if (det_avoid != nullptr) det_out.push_back(det_avoid);
    if (b.obstacle_observer != nullptr) det_out.push_back(b.obstacle_observer);
    event_task_ = std::make_unique<EventDetectorTask>(cfg.event_detector, cfg.stereo_match, event_cameras_,
                                                      EventDetectorTask::Inputs{b.event_packets, *imu_events},
                                                      std::move(det_out));
  }
  if (avoid) {
    std::vector<Channel<msg::AvoidanceStatus>*> status_out{status_avoid};
    if (b.avoidance_observer != nullptr) status_out.push_back(b.avoidance_observer);
    avoidance_task_ = std::make_unique<AvoidanceTask>(
        cfg.avoidance, position, event_cameras_, AvoidanceTask::Inputs{*det_avoid, *est_avoid, *ref_avoid},
        AvoidanceTask::Outputs{*cmd_avoid, std::move(status_out)}, events_to_command_ns,
        AvoidanceTask::Delay{s_to_ns(cfg.perception.added_latency_s), s_to_ns(cfg.perception.added_latency_from_s)});
  }

  if (recorder != nullptr) {
    // Capacities cover a 20 ms recorder period at the producers' rates with margin.
    sensor_io_->record_to(&recorder->add_topic<msg::ImuSample>("/imu", 256),
                          &recorder->add_topic<msg::PoseMeasurement>("/pose", 32),
                          needs.rangefinder ? &recorder->add_topic<msg::RangeSample>("/range", 16) : nullptr);
    // One camera feeds the detector of this mission; its frames are recorded where they enter.
    const msg::CameraDescription& camera = cfg.frames_camera();
    if (tag_task_) {
      tag_task_->record_to(&recorder->add_topic<msg::TargetDetection>("/detection", 8),
                           &recorder->add_frame_topic("/camera", camera.width_px, camera.height_px));
    }
    if (gap_task_) {
      gap_task_->record_to(gap_camera ? &recorder->add_topic<msg::PoseMeasurement>("/gap_pose", 8) : nullptr,
                           &recorder->add_frame_topic("/camera", camera.width_px, camera.height_px));
      if (sightings) gap_task_->record_sightings_to(&recorder->add_topic<msg::GapSighting>("/gap_sighting", 8));
    }
    ekf_task_->record_to(&recorder->add_topic<msg::StateEstimate>(
        "/estimate", 64, "/estimate_pose", codec::PoseInFrameCodec::schema_name(), codec::PoseInFrameCodec::json_schema(),
        &codec::PoseInFrameCodec::encode));
    if (avoidance_task_) avoidance_task_->record_to(&recorder->add_topic<msg::AvoidanceStatus>("/avoidance", 64));
    auto& rate_topic = recorder->add_topic<msg::RateThrustCommand>("/rate_command", 32);
    if (controller_) controller_->record_to(&rate_topic);
    if (mpc_) mpc_->record_to(&rate_topic);
    if (b.motors != nullptr) rate_loop_->record_to(&recorder->add_topic<msg::MotorCommand>("/motor_command", 256));
    if (b.rate_commands != nullptr) {
      rate_loop_->record_setpoints_to(&recorder->add_topic<msg::RateThrustCommand>("/rate_setpoint", 256));
    }
    mission_->record_to(&recorder->add_topic<msg::ReferenceSegment>(
                            "/reference", 16, "/reference_pose", codec::PoseInFrameCodec::schema_name(),
                            codec::PoseInFrameCodec::json_schema(), &codec::PoseInFrameCodec::encode_reference),
                        &recorder->add_topic<msg::MissionStatus>("/mission_status", 16));
    if (arms_rate != nullptr) mission_->record_arms_to(&recorder->add_topic<msg::ArmCommand>("/arm_target", 16));
    if (mission_logic_->speed_governor() != nullptr) {
      mission_->record_governor_to(&recorder->add_topic<msg::SpeedGovernorStatus>("/speed_governor", 16));
    }
  }
}

FlightGraph::~FlightGraph() = default;

void FlightGraph::add_to(RuntimeBase& runtime) {
  runtime.add(*sensor_io_);
  runtime.add(*rate_loop_);
  runtime.add(*ekf_task_);
  if (controller_) runtime.add(*controller_);
  if (mpc_) runtime.add(*mpc_);
  runtime.add(*mission_);
  runtime.set_storm_overruns(storm_overruns_);
  mission_->watch_deadline_storms(&runtime.deadline_storms());
  if (tag_task_) runtime.add(*tag_task_);
  if (gap_task_) runtime.add(*gap_task_);
  // The detector before the avoidance: in lockstep a packet's command is out in the same tick.
  if (event_task_) runtime.add(*event_task_);
  if (avoidance_task_) runtime.add(*avoidance_task_);
}

std::map<std::string, const Histogram*> FlightGraph::latencies() const {
  std::map<std::string, const Histogram*> out{
      {"imu_to_motor", &imu_to_motor_ns}, {"imu_to_estimate", &imu_to_estimate_ns}, {"imu_to_command", &imu_to_command_ns}};
  if (avoidance_task_) out.emplace("events_to_command", &events_to_command_ns);
  return out;
}

std::vector<const ChannelBase*> FlightGraph::channels() const { return channels_.list(); }

}  // namespace swiftlet::tasks
