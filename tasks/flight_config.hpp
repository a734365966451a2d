// SPDX-License-Identifier: Apache-2.0
// Everything the flight graph is configured by, and nothing of the world around it: the vehicle,
// the estimator, the controllers, the detectors and the mission's own section (its kit decides
// which). The simulator's configuration (sim/sim_config.hpp) embeds it; onboard and replay load
// it alone. Sections sit at the top level of the YAML (`ekf:`, `mpc:`, `hover:`, ...).
#pragma once
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/msg/gap_description.hpp"
#include "core/msg/vehicle.hpp"
#include "core/param_loader.hpp"
#include "core/params_box.hpp"
#include "pipelines/control/pampc/pampc_rti.hpp"
#include "pipelines/control/position_controller.hpp"
#include "pipelines/control/rate_controller.hpp"
#include "pipelines/estimation/ekf.hpp"
#include "pipelines/estimation/estimator_health.hpp"
#include "pipelines/mission/failsafe_overlay.hpp"
#include "pipelines/mission/mission.hpp"
#include "pipelines/perception/event/event_detector_params.hpp"
#include "pipelines/perception/gap_detector.hpp"
#include "pipelines/planning/obstacle_avoidance.hpp"
#include "pipelines/perception/tag_detector.hpp"
#include "pipelines/perception/tag_pose.hpp"
#include "pipelines/perception/gap_pose.hpp"

namespace swiftlet::tasks {

struct MissionKit;

// Where the flight graph's knowledge of the world comes from (`perception.mode`).
// oracle: the VIO-like pose source all along. camera (`gap`): gap detections in the forward
// fisheye (A.3.1) fused with the IMU, and during the approach and traverse only those; the pose
// source stands for the down-looking sensors that carry take-off, hover and recovery (A.2.6).
struct PerceptionParams {
  enum class Mode { Oracle, Camera };
  Mode mode = Mode::Oracle;
  double camera_rate_hz = 30.0;  // forward camera in camera mode (A.3.1: the detector runs > 30 Hz)
  // Injected latency of the obstacle pipeline (the avoidance uses each obstacle detection this much
  // after its stamp), from added_latency_from_s on: App. C's tau made a knob.
  double added_latency_s = 0.0;
  double added_latency_from_s = 0.0;
  template <class V> void visit(V& v) {
    v.choice("mode", mode, {{"oracle", Mode::Oracle}, {"camera", Mode::Camera}}, "oracle | camera");
    v.num("camera_rate_hz", camera_rate_hz, 1.0, 200.0, "forward camera frame rate in camera mode, Hz");
    v.num("added_latency_s", added_latency_s, 0.0, 0.5,
          "latency added to the obstacle detections before the avoidance uses them, s");
    v.num("added_latency_from_s", added_latency_from_s, 0.0, 3600.0, "mission time the added latency starts at, s");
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

struct FlightConfig {
  std::string mission;              // the kit's name
  const MissionKit* kit = nullptr;  // set with the mission (for_mission)
  std::string vehicle_file = "foldable_580g";
  estimation::EkfParams ekf;
  estimation::EstimatorHealthParams estimator_health;
  mission::FailsafeParams failsafe;
  ControllerChoice controller;
  control::PositionControllerParams position_controller;
  control::pampc::PampcRtiParams mpc;
  control::RateControllerParams rate_controller;
  ParamsBox mission_params;          // the kit's section (MissionKit::section)
  perception::TagDetectorParams tag_detector;
  perception::GapDetectorParams gap_detector;
  perception::GapPoseParams gap_pose;
  perception::TagPoseParams tag_pose;  // the printed pad's tags (in sim: the simulated pad's)
  msg::GapDescription gap;
  perception::EventDetectorParams event_detector;  // App. D.3.1 (dodge)
  perception::StereoMatchParams stereo_match;      // D.8 (dodge, stereo rig)
  planning::ObstacleAvoidanceParams avoidance;     // D.3.2 (dodge)
  PerceptionParams perception;
  msg::VehicleDescription vehicle;   // from the vehicle file (read separately, `vehicle.` keys)
  // The initial arm angles (App. E): X | H | O | T | "a1,a2,a3,a4" in degrees | random; empty: the
  // vehicle file's theta_rad. resolve_morphology() turns it into vehicle.theta_rad.
  std::string morphology;
  // The run's seed (not a parameter): what the flight graph draws at random (morphology=random,
  // fold_hover's random morphology) draws from it.
  uint64_t seed = 0;

  // A configuration of `kit`'s mission with every default; nullptr kit: unknown mission.
  static FlightConfig for_mission(const MissionKit& kit);
  // The mission's own parameters, typed (the kit's Params struct).
  template <class P> const P& mission_as() const { return mission_params.as<P>(); }
  template <class P> P& mission_as() { return mission_params.as<P>(); }

  template <class V> void visit(V& v) {
    v.text("vehicle_file", vehicle_file, "vehicle description in config/vehicles/, without .yaml");
    v.text("morphology", morphology, "initial arm angles: X, H, O, T, 'a1,a2,a3,a4' (deg) or random; empty: the vehicle's");
    v.section("ekf", ekf);
    v.section("estimator_health", estimator_health);
    v.section("failsafe", failsafe);
    v.section("controller", controller);
    v.section("position_controller", position_controller);
    v.section("mpc", mpc);
    v.section("rate_controller", rate_controller);
    if (!mission_params.empty()) v.section(mission_section(), mission_params);
    if (reads("tag_detector")) v.section("tag_detector", tag_detector);
    if (reads("tag_pose")) v.section("tag_pose", tag_pose);  // in sim, the simulated pad sets it
    if (reads("gap_detector")) v.section("gap_detector", gap_detector);
    if (reads("gap_pose")) v.section("gap_pose", gap_pose);
    if (reads("gap")) v.section("gap", gap);
    if (reads("event_detector")) v.section("event_detector", event_detector);
    if (reads("stereo_match")) v.section("stereo_match", stereo_match);
    if (reads("avoidance")) v.section("avoidance", avoidance);
    v.section("perception", perception);
  }
  void valid(const ParamReport& report) const;
  // With the vehicle read: `morphology` checked against its servo range ("" = fine); errors name
  // the key as `origin` gives it.
  std::string morphology_error() const;
  // Sets vehicle.theta_rad from `morphology` (random: drawn from `seed`) and rewrites `morphology`
  // as the resolved angles, so a recorded configuration replays the same vehicle. false + error
  // if it does not parse or no hoverable random morphology was found.
  bool resolve_morphology(std::string& error);
  // The controllers' parameters with what follows from the vehicle filled in: thrust limits
  // (c_max_frac of its full thrust), drag feed-forward, the MPC's camera (B.4).
  control::PositionControllerParams position_controller_for_vehicle() const;
  control::pampc::PampcRtiParams mpc_for_vehicle() const;
  // The camera whose frames the mission's detector reads (and the log records): for gap sightings
  // (fold_gap in camera mode) the vehicle's forward_camera for a vertical gap and its (down)
  // camera for a horizontal one; else its camera.
  const msg::CameraDescription& frames_camera() const;
  // Whether the mission reads this optional section (MissionKit::sections).
  bool reads(const char* section) const;

 private:
  const char* mission_section() const;
};

// The missions the flight graph can fly (tasks/missions/registry.cpp), and one by name.
const std::vector<const MissionKit*>& mission_kits();
const MissionKit* find_mission_kit(const std::string& name);
std::string mission_names();  // "hover, gap, ..." for messages

// After the parameters are read: the kit's data files (track.file, relative to base_dir) and the
// cross-checks. Errors are appended as "ORIGIN: key 'K': what".
void prepare_flight_config(FlightConfig& cfg, const std::string& base_dir, const ParamOrigins& origins,
                           std::vector<std::string>& errors);

// The flight part of a recorded configuration ({mission, config, vehicle}, as `swiftlet sim
// --record` writes on /config) with `sets` applied on top, validated like the YAML. Sections
// the flight graph does not read (the simulated world's) are left out; a --set must name a
// flight key.
bool flight_config_from_json(const nlohmann::json& j, const std::string& origin, const std::vector<std::string>& sets,
                             FlightConfig& out, std::vector<std::string>& errors);
nlohmann::json flight_config_to_json(const FlightConfig& cfg);

// config/vehicles/NAME.yaml into `out`, with `sets` (KEY=VALUE, the part after `--set vehicle.`)
// applied; errors name the file or the --set. `named_in`: where NAME came from, for the message
// when the file does not exist. False if the file cannot be read (other errors are appended).
bool load_vehicle_file(const std::string& config_dir, const std::string& name, const std::vector<std::string>& sets,
                       const std::string& named_in, msg::VehicleDescription& out, std::vector<std::string>& errors);

template <class M, class P>
std::unique_ptr<mission::Mission> mission_from_params(const FlightConfig& cfg) {
  return std::make_unique<M>(cfg.mission_as<P>());
}

}  // namespace swiftlet::tasks
