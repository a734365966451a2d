// SPDX-License-Identifier: Apache-2.0
#include "sim/sim_graph.hpp"

#include <array>
#include <sstream>
#include <stdexcept>

#include "sim/scene_markers.hpp"

namespace swiftlet::sim {

SimGraph::SimGraph(const SimConfig& cfg, uint64_t seed, Recorder* recorder) : cfg_(cfg) {
  cfg_.flight.seed = seed;
  std::string morph_error;
  if (!cfg_.flight.resolve_morphology(morph_error)) throw std::runtime_error("morphology: " + morph_error);
  const SimKit* kit = find_sim_kit(cfg_.mission());
  if (kit == nullptr) throw std::runtime_error("mission '" + cfg_.mission() + "' has no simulated world");
  world_ = kit->make(cfg_, seed);

  auto& motor = channels_.make<msg::MotorCommand>("rate_loop->plant", 8);
  auto& arm = channels_.make<msg::ArmCommand>("servo->plant", 8);
  auto& plant_imu = channels_.make<msg::ImuSample>("plant->sensor_io.imu", 64);
  auto& plant_pose = channels_.make<msg::PoseMeasurement>("plant->sensor_io.pose", 16);
  auto& truth = channels_.make<msg::StateEstimate>("plant->scorer.truth", 256);
  auto& ref_scorer = channels_.make<msg::ReferenceSegment>("mission->scorer.reference", 16);
  auto& status_scorer = channels_.make<msg::MissionStatus>("mission->scorer.status", 8);

  const msg::VehicleDescription& vehicle = cfg_.vehicle();
  plant_ = std::make_unique<QuadrotorPlant>(vehicle, cfg_.plant, world_->free_bodies());
  PlantStepHook* hook = world_->plant_hook();
  if (hook != nullptr) hook->attach(*plant_);
  imu_model_ = std::make_unique<ImuModel>(cfg_.vehicle().imu, stream_seed(seed, 1));
  pose_sensor_ = std::make_unique<PoseSensor>(vehicle.pose_sensor, cfg_.vio, stream_seed(seed, 2));
  const LandmarkWorld vio = world_->vio_world();
  if (vio.n_landmarks > 0) pose_sensor_->set_world(vio, vehicle.camera);
  imu_source_ = std::make_unique<drivers::ChannelImuSource>(plant_imu);
  pose_source_ = std::make_unique<drivers::ChannelPoseSource>(plant_pose);
  motor_sink_ = std::make_unique<drivers::ChannelMotorSink>(motor);
  servo_sink_ = std::make_unique<drivers::ChannelServoSink>(arm);

  Channel<msg::StateEstimate>* truth_sensors =
      world_->needs_truth() ? &channels_.make<msg::StateEstimate>("plant->sim_sensors.truth", 16) : nullptr;
  faults_ = std::make_unique<FaultInjector>(cfg_.fault, vehicle.f_max_N, stream_seed(seed, 11));
  plant_task_ = std::make_unique<SimVehicleTask>(
      *plant_, *imu_model_, *pose_sensor_, *faults_,
      SimVehicleTask::Channels{motor, arm, plant_imu, plant_pose, truth, truth_sensors});
  plant_task_->set_step_hook(hook);
  tasks::FlightGraph::Bindings bindings{*imu_source_, *pose_source_, motor_sink_.get(), nullptr,
                                        world_->observes_reference() ? &ref_scorer : nullptr, &status_scorer};
  bindings.servos = servo_sink_.get();
  bindings.compute_faults = &faults_->compute_faults();
  WorldContext world_ctx{channels_, truth_sensors, bindings, recorder != nullptr, faults_.get()};
  world_->bind(world_ctx);
  flight_ = std::make_unique<tasks::FlightGraph>(cfg_.flight, bindings, recorder);
  ScorerContext scorer_ctx{truth, ref_scorer, status_scorer, stop, *pose_sensor_, *flight_, plant_.get()};
  scorer_ = world_->make_scorer(scorer_ctx);
  if (recorder != nullptr) {
    const nlohmann::json scene = world_->scene();
    if (!scene.is_null()) recorder->write_now("/scene", kSceneUpdateSchema, scene_update_json_schema(), 0, scene.dump());
    plant_task_->record_to(&recorder->add_topic<msg::StateEstimate>(
        "/truth", 256, "/truth_pose", codec::PoseInFrameCodec::schema_name(), codec::PoseInFrameCodec::json_schema(),
        &codec::PoseInFrameCodec::encode));
    std::array<SceneObjectPose, SceneObjectsTask::kMaxObjects> probe;
    if (world_->moving_objects(0, probe) > 0) {
      scene_objects_task_ = std::make_unique<SceneObjectsTask>(
          [w = world_.get()](int64_t t_ns, std::span<SceneObjectPose> out) { return w->moving_objects(t_ns, out); },
          recorder->add_topic<SceneObjectPose>("/scene_objects", 4 * SceneObjectsTask::kMaxObjects));
    }
    recorder_task_ = std::make_unique<tasks::RecorderTask>(*recorder);
    if (cfg_.fault.recorder_stall.for_s > 0.0) {
      const int64_t from = s_to_ns(cfg_.fault.recorder_stall.at_s);
      recorder_task_->stall({from, from + s_to_ns(cfg_.fault.recorder_stall.for_s), s_to_ns(cfg_.fault.recorder_stall.ms * 1e-3)});
    }
  }
}

SimGraph::~SimGraph() = default;

nlohmann::json SimGraph::world_summary() const { return world_->summary(); }

nlohmann::json SimGraph::truth_summary() const {
  const PlantState& s = plant_->state();
  const SimVehicleTask::TruthExtremes& e = plant_task_->extremes();
  const auto vec = [](const Eigen::Vector3d& v) { return nlohmann::json::array({v.x(), v.y(), v.z()}); };
  return {{"final_p_W", vec(s.p_WB)},
          {"final_speed_mps", s.v_WB.norm()},
          {"max_speed_mps", e.max_speed_mps},
          {"max_tilt_rad", e.max_tilt_rad},
          {"max_height_m", e.max_height_m},
          {"max_ground_speed_mps", e.max_ground_speed_mps}};
}

void SimGraph::add_to(RuntimeBase& runtime) {
  runtime.add(*plant_task_);
  world_->add_to(runtime);
  flight_->add_to(runtime);
  runtime.add(*scorer_);
  if (scene_objects_task_) runtime.add(*scene_objects_task_);
  if (recorder_task_) runtime.add(*recorder_task_);
}

std::vector<const ChannelBase*> SimGraph::channels() const {
  std::vector<const ChannelBase*> out = channels_.list();
  for (const auto* c : flight_->channels()) out.push_back(c);
  return out;
}

std::string SimGraph::describe() const {
  std::ostringstream s;
  s << "flight graph (sim " << cfg_.mission() << ", vehicle " << cfg_.vehicle().name << ")\n";
  for (const auto* c : channels()) s << "  channel " << c->name() << " [capacity " << c->capacity() << "]\n";
  return s.str();
}

}  // namespace swiftlet::sim
