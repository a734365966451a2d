// SPDX-License-Identifier: Apache-2.0
// Everything `swiftlet sim MISSION` is configured by: the flight graph's configuration
// (tasks/flight_config.hpp) and the simulated world around it — plant, sensor models, the
// landing world, rendering, faults. Read from config/missions/MISSION.yaml (or --config), the
// vehicle file it names (config/vehicles/NAME.yaml) and --set overrides (`vehicle.*` keys go to
// the vehicle file). Parsed once, all errors collected, before anything runs.
#pragma once
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/param_loader.hpp"
#include "sim/imu_model.hpp"
#include "sim/platform_path.hpp"
#include "sim/pose_sensor.hpp"
#include "sim/quadrotor_plant.hpp"
#include "sim/rangefinder.hpp"
#include "sim/pillar.hpp"
#include "sim/sim_event_camera_task.hpp"
#include "sim/thrown_objects.hpp"
#include "sim/render/camera_renderer.hpp"
#include "sim/render/surfaces.hpp"
#include "sim/render/tag_texture.hpp"
#include "tasks/flight_config.hpp"

namespace swiftlet::sim {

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
  tasks::FlightConfig flight;   // the mission, vehicle and flight graph
  double duration_s = 60.0;     // time limit in sim time
  PlantParams plant;
  VioDegradationParams vio;     // how the pose sensor degrades here (the sensor is the vehicle's)
  PlatformParams platform;
  LandingPadParams pad;
  GroundParams ground;
  RangefinderParams rangefinder;
  RenderParams render;
  LandingSimParams landing_sim;
  FaultParams fault;
  EventCameraSimParams event_camera;  // App. D's event cameras (worlds that read "event_camera")
  ThrowParams throws;                 // objects thrown at the vehicle (worlds that read "throw")
  PillarParams pillar;                // a static obstacle and its range oracle (worlds that read "pillar")
  std::span<const char* const> world_sections;  // the sim kit's (SimKit::sections)

  const std::string& mission() const { return flight.mission; }
  const msg::VehicleDescription& vehicle() const { return flight.vehicle; }

  // The flight graph's sections and the world's side by side at the top level of the YAML.
  template <class V> void visit(V& v) {
    flight.visit(v);
    v.num("duration_s", duration_s, 1.0, 3600.0, "sim-time limit of the run, s");
    v.section("plant", plant);
    v.section("vio", vio);
    if (reads("platform")) v.section("platform", platform);
    if (reads("pad")) v.section("pad", pad);
    if (reads("ground")) v.section("ground", ground);
    if (reads("rangefinder")) v.section("rangefinder", rangefinder);
    if (reads("render")) v.section("render", render);
    if (reads("landing_sim")) v.section("landing_sim", landing_sim);
    if (reads("fault")) v.section("fault", fault);
    if (reads("event_camera")) v.section("event_camera", event_camera);
    if (reads("throw")) v.section("throw", throws);
    if (reads("pillar")) v.section("pillar", pillar);
  }
  void valid(const ParamReport& report) const { flight.valid(report); }
  bool reads(const char* section) const {
    for (const char* s : world_sections) {
      if (std::string_view(s) == section) return true;
    }
    return false;
  }
};

// The resolved configuration as JSON (exact doubles): recordings carry it on "/config" so a
// replay runs with exactly the parameters of the recorded flight (tasks::flight_config_from_json).
nlohmann::json sim_config_to_json(const SimConfig& cfg);

// Loads the configuration; on failure returns false with one message per problem.
bool load_sim_config(const std::string& config_dir, const std::string& mission, const std::string& config_file,
                     const std::vector<std::string>& sets, SimConfig& out, std::vector<std::string>& errors);

}  // namespace swiftlet::sim
