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

#include "core/msg/gap_description.hpp"
#include "core/param_loader.hpp"
#include "sim/faults.hpp"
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
// Where the world's gap differs from the one the flight is told (`gap.*`, then only a prior of
// where to look): fold_gap in camera mode measures the real one. Sim only.
struct GapTruthParams {
  Eigen::Vector3d offset_W_m = Eigen::Vector3d::Zero();  // the frame stands this far from gap.center_W
  double roll_offset_deg = 0.0;                           // and turned this much more about W x
  double width_m = 0.0;                                   // opening sides; 0: as gap.width_m, gap.height_m
  double height_m = 0.0;
  template <class V> void visit(V& v) {
    v.num("offset_W_m", offset_W_m, -100.0, 100.0, "the world's gap centre minus gap.center_W, m");
    v.num("roll_offset_deg", roll_offset_deg, -90.0, 90.0, "the world's gap roll minus gap.roll_deg, deg");
    v.num("width_m", width_m, 0.0, 10.0, "the world's opening width (0: gap.width_m), m");
    v.num("height_m", height_m, 0.0, 10.0, "the world's opening height (0: gap.height_m), m");
  }
  msg::GapDescription applied_to(msg::GapDescription g) const {
    g.center_W += offset_W_m;
    g.roll_deg += roll_offset_deg;
    if (width_m > 0.0) g.width_m = width_m;
    if (height_m > 0.0) g.height_m = height_m;
    return g;
  }
};

struct LandingSimParams {
  double camera_rate_hz = 20.0;  // down-camera frames (F.2.2: detection at 20 Hz)
  double touchdown_tol_m = 0.25; // success: touch-down this close to the pad centre (issue 05)
  template <class V> void visit(V& v) {
    v.num("camera_rate_hz", camera_rate_hz, 1.0, 200.0, "down-camera frame rate, Hz");
    v.num("touchdown_tol_m", touchdown_tol_m, 0.01, 5.0, "touch-down distance from the pad centre that succeeds, m");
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
  GapTruthParams gap_truth;           // fold_gap: the world's gap where it is not the configured one
  FaultParams fault;                  // injected faults (sim/faults.hpp)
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
    if (reads("gap_truth")) v.section("gap_truth", gap_truth);
    fault.detection_gap_keys = reads("fault");
    v.section("fault", fault);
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
