// SPDX-License-Identifier: Apache-2.0
// Everything `swiftlet sim MISSION` is configured by: config/missions/MISSION.yaml (or --config),
// the vehicle file it names (config/vehicles/NAME.yaml) and --set overrides (`vehicle.*` keys go
// to the vehicle file). Parsed once, all errors collected, before anything runs.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/msg/vehicle.hpp"
#include "pipelines/control/pampc/pampc_rti.hpp"
#include "pipelines/control/position_controller.hpp"
#include "pipelines/control/rate_controller.hpp"
#include "pipelines/estimation/ekf.hpp"
#include "core/msg/gap_description.hpp"
#include "pipelines/mission/gap_mission.hpp"
#include "pipelines/mission/hover_mission.hpp"
#include "pipelines/mission/sampled_trajectory.hpp"
#include "pipelines/mission/track_mission.hpp"
#include "pipelines/mission/pampc_circle_mission.hpp"
#include "pipelines/mission/pampc_darkness_mission.hpp"
#include "pipelines/mission/pampc_hover_to_hover_mission.hpp"
#include "sim/imu_model.hpp"
#include "sim/pose_sensor.hpp"
#include "sim/quadrotor_plant.hpp"
#include "sim/platform_path.hpp"
#include "tasks/gap_detector_task.hpp"
#include "sim/rangefinder.hpp"
#include "sim/render/camera_renderer.hpp"
#include "sim/render/surfaces.hpp"
#include "sim/render/tag_texture.hpp"
#include "pipelines/mission/landing_mission.hpp"
#include "pipelines/perception/gap_detector.hpp"
#include "pipelines/perception/tag_detector.hpp"
#include "pipelines/perception/tag_pose.hpp"

namespace swiftlet::tasks {

// Where the flight graph's knowledge of the world comes from (DESIGN §5 `perception.mode`).
// oracle: the VIO-like pose sensor all along. camera (`gap`): gap detections in the forward
// fisheye (A.3.1) fused with the IMU, and during the approach and traverse only those; the pose
// sensor stands for the down-looking sensors that carry take-off, hover and recovery (A.2.6).
struct PerceptionParams {
  enum class Mode { Oracle, Camera };
  Mode mode = Mode::Oracle;
  double camera_rate_hz = 30.0;  // forward camera in camera mode (A.3.1: the detector runs > 30 Hz)
  template <class V> void visit(V& v) {
    v.choice("mode", mode, {{"oracle", Mode::Oracle}, {"camera", Mode::Camera}}, "oracle | camera");
    v.num("camera_rate_hz", camera_rate_hz, 1.0, 200.0, "forward camera frame rate in camera mode, Hz");
  }
};

// Which outer-loop controller runs in the 100 Hz slot.
struct ControllerChoice {
  enum class Type { Position, Pampc };
  Type type = Type::Position;
  double deadline_ms = 5.0;  // an MPC solve longer than this counts as an overrun
  template <class V> void visit(V& v) {
    v.choice("type", type, {{"position", Type::Position}, {"pampc", Type::Pampc}}, "position | pampc");
    v.num("deadline_ms", deadline_ms, 0.1, 10.0, "MPC solve deadline, ms");
  }
};

// The simulated landing world beyond the platform itself (mission `landing`).
struct LandingSimParams {
  double camera_rate_hz = 20.0;  // down-camera frames (F.2.2: detection at 20 Hz)
  double touchdown_tol_m = 0.25; // success: touch-down this close to the pad centre (issue 05)
  template <class V> void visit(V& v) {
    v.num("camera_rate_hz", camera_rate_hz, 1.0, 200.0, "down-camera frame rate, Hz");
    v.num("touchdown_tol_m", touchdown_tol_m, 0.01, 5.0, "touch-down distance from the pad centre that succeeds, m");
  }
};

// Injected faults (DESIGN §4 `fault.*`). detection_gap_s: the down camera goes dark (no frames
// reach the tag detector) for this long, starting detection_gap_after_s after the pad first came
// into its view — a forced gap during tracking (issue 05); 0 = none.
struct FaultParams {
  double detection_gap_s = 0.0;
  double detection_gap_after_s = 3.0;
  template <class V> void visit(V& v) {
    v.num("detection_gap_s", detection_gap_s, 0.0, 3600.0, "down-camera blackout duration, s (0: none)");
    v.num("detection_gap_after_s", detection_gap_after_s, 0.0, 3600.0,
          "blackout start after the pad first comes into the camera's view, s");
  }
};

struct SimConfig {
  std::string mission;          // from the command line
  std::string vehicle_file = "foldable_580g";
  double duration_s = 60.0;     // time limit in sim time
  sim::PlantParams plant;
  sim::ImuModelParams imu;
  sim::PoseSensorParams pose;
  estimation::EkfParams ekf;
  ControllerChoice controller;
  control::PositionControllerParams position_controller;
  control::pampc::PampcRtiParams mpc;
  control::RateControllerParams rate_controller;
  mission::HoverMissionParams hover;
  mission::GapMissionParams gap_mission;
  mission::PampcCircleParams circle;
  mission::PampcHoverToHoverParams hover_to_hover;
  mission::PampcDarknessParams darkness;
  mission::TrackMissionParams track;
  mission::LandingMissionParams landing;
  perception::TagDetectorParams tag_detector;
  perception::GapDetectorParams gap_detector;
  GapPoseParams gap_pose;
  perception::TagPoseParams tag_pose;  // landing: filled from the sim's pad (its tag sizes and ids)
  sim::PlatformParams platform;
  sim::LandingPadParams pad;
  sim::GroundParams ground;
  sim::RangefinderParams rangefinder;
  sim::RenderParams render;
  LandingSimParams landing_sim;
  FaultParams fault;
  msg::GapDescription gap;
  PerceptionParams perception;
  msg::VehicleDescription vehicle;  // from the vehicle file
  mission::SampledTrajectory track_trajectory;  // read from track.file (mission `track`)

  template <class V> void visit(V& v) {
    v.text("vehicle_file", vehicle_file, "vehicle description in config/vehicles/, without .yaml");
    v.num("duration_s", duration_s, 1.0, 3600.0, "sim-time limit of the run, s");
    v.section("plant", plant);
    v.section("imu", imu);
    v.section("pose_sensor", pose);
    v.section("ekf", ekf);
    v.section("controller", controller);
    v.section("position_controller", position_controller);
    v.section("mpc", mpc);
    v.section("rate_controller", rate_controller);
    v.section("hover", hover);
    v.section("gap_mission", gap_mission);
    v.section("circle", circle);
    v.section("hover_to_hover", hover_to_hover);
    v.section("darkness", darkness);
    v.section("track", track);
    v.section("landing", landing);
    v.section("tag_detector", tag_detector);
    v.section("gap_detector", gap_detector);
    v.section("gap_pose", gap_pose);
    v.section("platform", platform);
    v.section("pad", pad);
    v.section("ground", ground);
    v.section("rangefinder", rangefinder);
    v.section("render", render);
    v.section("landing_sim", landing_sim);
    v.section("fault", fault);
    v.section("gap", gap);
    v.section("perception", perception);
  }
};

// The missions `swiftlet sim` knows.
const std::vector<std::string>& known_missions();

// The resolved configuration as JSON (exact doubles), and back: recordings carry it on "/config"
// so a replay runs with exactly the parameters of the recorded flight.
nlohmann::json sim_config_to_json(const SimConfig& cfg);
bool sim_config_from_json(const nlohmann::json& j, const std::string& origin, const std::vector<std::string>& sets,
                          SimConfig& out, std::vector<std::string>& errors);

// Loads the configuration; on failure returns false with one message per problem.
bool load_sim_config(const std::string& config_dir, const std::string& mission, const std::string& config_file,
                     const std::vector<std::string>& sets, SimConfig& out, std::vector<std::string>& errors);

}  // namespace swiftlet::tasks
