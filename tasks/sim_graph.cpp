// SPDX-License-Identifier: Apache-2.0
#include "tasks/sim_graph.hpp"

#include <sstream>

#include "sim/render/gap_pattern.hpp"
#include "sim/render/surfaces.hpp"

namespace swiftlet::tasks {

namespace {

bool is_pampc_mission(const std::string& m) { return m.rfind("pampc_", 0) == 0; }

// What the VIO can track in the PAMPC missions' rooms (B.5.2): the features' centroid, or the two
// light spots behind and beside the wall, and the textured take-off pad. Other missions: nothing,
// and the pose sensor never degrades.
sim::LandmarkWorld vio_world(const SimConfig& cfg) {
  sim::LandmarkWorld w;
  if (cfg.mission == "pampc_circle") {
    w.add_landmark(cfg.circle.poi_W);
  } else if (cfg.mission == "pampc_hover_to_hover") {
    w.add_landmark(cfg.hover_to_hover.poi_W);
  } else if (cfg.mission == "pampc_darkness") {
    w.add_landmark(cfg.darkness.spot_a_W);
    w.add_landmark(cfg.darkness.spot_b_W);
    if (cfg.darkness.wall_height_m > 0.0) {
      w.add_wall(sim::Wall{cfg.darkness.wall_from_W, cfg.darkness.wall_to_W, cfg.darkness.wall_height_m});
    }
  } else {
    return w;
  }
  if (cfg.pose.takeoff_pad_ahead_m > 0.0) {
    w.add_landmark(sim::takeoff_pad_W(cfg.plant.p0_W, cfg.plant.yaw0_rad, cfg.pose.takeoff_pad_ahead_m));
  }
  return w;
}

}  // namespace

SimGraph::SimGraph(const SimConfig& cfg, uint64_t seed, Recorder* recorder) : cfg_(cfg) {
  // Independent, reproducible noise streams per sensor, all derived from the one seed.
  const uint64_t imu_seed = seed * 0x9E3779B97F4A7C15ULL + 1;
  const uint64_t pose_seed = seed * 0x9E3779B97F4A7C15ULL + 2;

  auto& motor = channels_.make<msg::MotorCommand>("rate_loop->plant", 8);
  auto& arm = channels_.make<msg::ArmCommand>("servo->plant", 8);
  auto& plant_imu = channels_.make<msg::ImuSample>("plant->sensor_io.imu", 64);
  auto& plant_pose = channels_.make<msg::PoseMeasurement>("plant->sensor_io.pose", 16);
  auto& truth = channels_.make<msg::StateEstimate>("plant->scorer.truth", 256);
  auto& ref_scorer = channels_.make<msg::ReferenceSegment>("mission->scorer.reference", 16);
  auto& status_scorer = channels_.make<msg::MissionStatus>("mission->scorer.status", 8);

  plant_ = std::make_unique<sim::QuadrotorPlant>(cfg_.vehicle, cfg_.plant);
  imu_model_ = std::make_unique<sim::ImuModel>(cfg_.imu, imu_seed);
  pose_sensor_ = std::make_unique<sim::PoseSensor>(cfg_.pose, pose_seed);
  const sim::LandmarkWorld world = vio_world(cfg_);
  if (world.n_landmarks > 0) pose_sensor_->set_world(world, cfg_.vehicle.camera);
  imu_source_ = std::make_unique<sim::SimImuSource>(plant_imu);
  pose_source_ = std::make_unique<sim::SimPoseSource>(plant_pose);
  motor_sink_ = std::make_unique<sim::SimMotorSink>(motor);

  const bool landing = cfg_.mission == "landing";
  const bool gap_camera = cfg_.mission == "gap" && cfg_.perception.mode == PerceptionParams::Mode::Camera;
  Channel<msg::StateEstimate>* truth_sensors =
      landing || gap_camera ? &channels_.make<msg::StateEstimate>("plant->sim_sensors.truth", 16) : nullptr;
  plant_task_ = std::make_unique<sim::SimVehicleTask>(
      *plant_, *imu_model_, *pose_sensor_,
      sim::SimVehicleTask::Channels{motor, arm, plant_imu, plant_pose, truth, truth_sensors});
  // The landing scorer reads no references: no observer channel to fill and drop.
  FlightGraph::Bindings bindings{*imu_source_, *pose_source_, *motor_sink_, landing ? nullptr : &ref_scorer,
                                 &status_scorer};
  Channel<msg::TargetDetection>* det_scorer = nullptr;
  if (landing) {
    // The pad's tags define what the onboard tag pose expects (onboard: configure tag_pose for
    // the printed pad); the world: textured ground and the pad on its vehicle.
    scene_ = std::make_unique<sim::Scene>();
    sim::add_ground(*scene_, cfg_.ground);
    const sim::LandingPad pad = sim::add_landing_pad(*scene_, cfg_.pad);
    cfg_.tag_pose.tag_size_m = pad.outer.size_m;
    cfg_.tag_pose.nested_tag_id = pad.inner.id;
    cfg_.tag_pose.nested_tag_size_m = pad.inner.size_m > 0.0 ? pad.inner.size_m : cfg_.tag_pose.nested_tag_size_m;
    cfg_.platform = sim::randomized(cfg_.platform, seed * 0x9E3779B97F4A7C15ULL + 5);
    platform_ = std::make_unique<sim::PlatformPath>(cfg_.platform);
    camera_ = std::make_unique<sim::CameraRenderer>(cfg_.vehicle.camera, cfg_.render, seed * 0x9E3779B97F4A7C15ULL + 3);
    rangefinder_ = std::make_unique<sim::Rangefinder>(cfg_.rangefinder, seed * 0x9E3779B97F4A7C15ULL + 4);
    frames_ = std::make_unique<FramePool>(cfg_.vehicle.camera.width_px, cfg_.vehicle.camera.height_px);
    auto& range = channels_.make<msg::RangeSample>("sim_sensors->sensor_io.range", 32);
    range_source_ = std::make_unique<sim::SimRangeSource>(range);
    landing_sensors_ = std::make_unique<sim::SimLandingSensorsTask>(
        sim::SimLandingSensorsTask::World{*scene_, pad.plane, cfg_.pad.size_m, *platform_, *camera_, *rangefinder_},
        sim::SimLandingSensorsTask::Channels{*truth_sensors, *frames_, range}, cfg_.landing_sim.camera_rate_hz,
        sim::SimLandingSensorsTask::Blackout{cfg_.fault.detection_gap_s, cfg_.fault.detection_gap_after_s});
    det_scorer = &channels_.make<msg::TargetDetection>("tag_detector->scorer", 16);
    bindings.frames = frames_.get();
    bindings.range = range_source_.get();
    bindings.detection_observer = det_scorer;
  }
  Channel<msg::PoseMeasurement>* gap_pose_scorer = nullptr;
  if (gap_camera) {
    // The forward fisheye sees the textured ground and the gap frame with its pattern.
    scene_ = std::make_unique<sim::Scene>();
    sim::add_ground(*scene_, cfg_.ground);
    sim::add_gap_frame(*scene_, cfg_.gap);
    camera_ = std::make_unique<sim::CameraRenderer>(cfg_.vehicle.camera, cfg_.render, seed * 0x9E3779B97F4A7C15ULL + 3);
    frames_ = std::make_unique<FramePool>(cfg_.vehicle.camera.width_px, cfg_.vehicle.camera.height_px);
    gap_camera_ = std::make_unique<sim::SimGapCameraTask>(*scene_, *camera_, *truth_sensors, *frames_,
                                                          cfg_.perception.camera_rate_hz);
    gap_pose_scorer = &channels_.make<msg::PoseMeasurement>("gap_detector->scorer", 16);
    bindings.frames = frames_.get();
    bindings.gap_pose_observer = gap_pose_scorer;
  }
  flight_ = std::make_unique<FlightGraph>(cfg_, bindings, recorder);
  if (landing) {
    scorer_ = std::make_unique<LandingScorerTask>(LandingScorerTask::Inputs{truth, status_scorer, *det_scorer},
                                                  *platform_, cfg_.landing_sim.camera_rate_hz,
                                                  cfg_.landing_sim.touchdown_tol_m, s_to_ns(cfg_.duration_s), stop);
    static_cast<LandingScorerTask&>(*scorer_).observe_blackout(landing_sensors_.get());
  } else if (cfg_.mission == "gap") {
    scorer_ = std::make_unique<GapScorerTask>(GapScorerTask::Inputs{truth, ref_scorer, status_scorer, gap_pose_scorer},
                                              cfg_.gap, cfg_.vehicle, s_to_ns(cfg_.duration_s), stop,
                                              gap_camera ? cfg_.perception.camera_rate_hz : 0.0);
  } else if (is_pampc_mission(cfg_.mission)) {
    PampcScorerTask::Setup setup;
    setup.camera = cfg_.vehicle.camera;
    setup.world = world;
    setup.min_depth_m = cfg_.pose.landmark_min_depth_m;
    setup.nominal_speed_mps = cfg_.mission == "pampc_circle"     ? cfg_.circle.speed_mps
                              : cfg_.mission == "pampc_darkness" ? cfg_.darkness.speed_mps
                                                                 : -1.0;
    // A step reference (hover_to_hover) starts as far from the vehicle as the jump is long.
    if (cfg_.mission == "pampc_hover_to_hover") {
      setup.max_deviation_m += (cfg_.hover_to_hover.p2_W - cfg_.hover_to_hover.p1_W).norm();
    }
    setup.time_limit_ns = s_to_ns(cfg_.duration_s);
    scorer_ = std::make_unique<PampcScorerTask>(PampcScorerTask::Inputs{truth, ref_scorer, status_scorer}, setup,
                                                pose_sensor_.get(), flight_->mpc(), stop);
  } else {
    scorer_ = std::make_unique<HoverScorerTask>(
        HoverScorerTask::Inputs{truth, ref_scorer, status_scorer}, s_to_ns(cfg_.duration_s), stop,
        cfg_.mission == "track" ? msg::MissionMode::Track : msg::MissionMode::Hover);
  }
  if (recorder != nullptr) {
    plant_task_->record_to(&recorder->add_topic<msg::StateEstimate>("/truth", 256));
    recorder_task_ = std::make_unique<RecorderTask>(*recorder);
  }
}

SimGraph::~SimGraph() = default;

void SimGraph::add_to(RuntimeBase& runtime) {
  runtime.add(*plant_task_);
  if (landing_sensors_) runtime.add(*landing_sensors_);
  if (gap_camera_) runtime.add(*gap_camera_);
  flight_->add_to(runtime);
  runtime.add(*scorer_);
  if (recorder_task_) runtime.add(*recorder_task_);
}

std::vector<const ChannelBase*> SimGraph::channels() const {
  std::vector<const ChannelBase*> out = channels_.list();
  for (const auto* c : flight_->channels()) out.push_back(c);
  return out;
}

std::string SimGraph::describe() const {
  std::ostringstream s;
  s << "flight graph (sim " << cfg_.mission << ", vehicle " << cfg_.vehicle.name << ")\n";
  for (const auto* c : channels()) s << "  channel " << c->name() << " [capacity " << c->capacity() << "]\n";
  return s.str();
}

}  // namespace swiftlet::tasks
