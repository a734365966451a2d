// SPDX-License-Identifier: Apache-2.0
#include "tasks/sim_graph.hpp"

#include <sstream>
#include <stdexcept>

namespace swiftlet::tasks {

SimGraph::SimGraph(const SimConfig& cfg, uint64_t seed) : cfg_(cfg) {
  // Independent, reproducible noise streams per sensor, all derived from the one seed.
  const uint64_t imu_seed = seed * 0x9E3779B97F4A7C15ULL + 1;
  const uint64_t pose_seed = seed * 0x9E3779B97F4A7C15ULL + 2;

  auto& motor = make<msg::MotorCommand>("rate_loop->plant", 8);
  auto& arm = make<msg::ArmCommand>("servo->plant", 8);
  auto& plant_imu = make<msg::ImuSample>("plant->sensor_io.imu", 64);
  auto& plant_pose = make<msg::PoseMeasurement>("plant->sensor_io.pose", 16);
  auto& truth = make<msg::StateEstimate>("plant->scorer.truth", 256);
  auto& imu_ekf = make<msg::ImuSample>("imu->ekf", 64);
  auto& imu_rate = make<msg::ImuSample>("imu->rate_loop", 16);
  auto& pose_ekf = make<msg::PoseMeasurement>("pose->ekf", 16);
  auto& est_ctrl = make<msg::StateEstimate>("ekf->controller", 8);
  auto& est_rate = make<msg::StateEstimate>("ekf->rate_loop", 8);
  auto& est_mission = make<msg::StateEstimate>("ekf->mission", 8);
  auto& cmd_rate = make<msg::RateThrustCommand>("controller->rate_loop", 8);
  auto& ref_ctrl = make<msg::ReferenceSegment>("mission->controller", 8);
  auto& ref_scorer = make<msg::ReferenceSegment>("mission->scorer.reference", 16);
  auto& status_scorer = make<msg::MissionStatus>("mission->scorer.status", 8);

  if (!rate_controller_.init(cfg_.vehicle, cfg_.rate_controller)) {
    throw std::runtime_error("rate controller: Riccati solve failed for vehicle '" + cfg_.vehicle.name + "'");
  }
  ekf_.init(cfg_.ekf);
  plant_ = std::make_unique<sim::QuadrotorPlant>(cfg_.vehicle, cfg_.plant);
  imu_model_ = std::make_unique<sim::ImuModel>(cfg_.imu, imu_seed);
  pose_sensor_ = std::make_unique<sim::PoseSensor>(cfg_.pose, pose_seed);
  imu_source_ = std::make_unique<sim::SimImuSource>(plant_imu);
  pose_source_ = std::make_unique<sim::SimPoseSource>(plant_pose);
  motor_sink_ = std::make_unique<sim::SimMotorSink>(motor);

  plant_task_ = std::make_unique<sim::SimVehicleTask>(
      *plant_, *imu_model_, *pose_sensor_, sim::SimVehicleTask::Channels{motor, arm, plant_imu, plant_pose, truth});
  sensor_io_ = std::make_unique<SensorIoTask>(*imu_source_, *pose_source_,
                                              SensorIoTask::Outputs{{&imu_ekf, &imu_rate}, {&pose_ekf}});
  rate_loop_ = std::make_unique<RateLoopTask>(rate_controller_, RateLoopTask::Inputs{imu_rate, cmd_rate, est_rate},
                                              *motor_sink_, imu_to_motor_ns);
  ekf_task_ = std::make_unique<EkfTask>(ekf_, EkfTask::Inputs{imu_ekf, pose_ekf},
                                        std::vector<Channel<msg::StateEstimate>*>{&est_ctrl, &est_rate, &est_mission});
  controller_ = std::make_unique<ControllerTask>(cfg_.position_controller, ControllerTask::Inputs{est_ctrl, ref_ctrl},
                                                 cmd_rate);
  mission_ = std::make_unique<MissionTask>(cfg_.hover, est_mission,
                                           MissionTask::Outputs{{&ref_ctrl, &ref_scorer}, {&status_scorer}});
  scorer_ = std::make_unique<HoverScorerTask>(HoverScorerTask::Inputs{truth, ref_scorer, status_scorer},
                                              s_to_ns(cfg_.duration_s), stop);
}

SimGraph::~SimGraph() = default;

void SimGraph::add_to(RuntimeBase& runtime) {
  runtime.add(*plant_task_);
  runtime.add(*sensor_io_);
  runtime.add(*rate_loop_);
  runtime.add(*ekf_task_);
  runtime.add(*controller_);
  runtime.add(*mission_);
  runtime.add(*scorer_);
}

std::vector<const ChannelBase*> SimGraph::channels() const {
  std::vector<const ChannelBase*> out;
  for (const auto& c : channels_) out.push_back(c.get());
  return out;
}

std::string SimGraph::describe() const {
  std::ostringstream s;
  s << "flight graph (sim " << cfg_.mission << ", vehicle " << cfg_.vehicle.name << ")\n";
  for (const auto& c : channels_) s << "  channel " << c->name() << " [capacity " << c->capacity() << "]\n";
  return s.str();
}

}  // namespace swiftlet::tasks
