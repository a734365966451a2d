// SPDX-License-Identifier: Apache-2.0
// One registration per mission: its name, its parameter section, what the flight graph must
// wire for it (detectors, range) and its state machine. The flight graph and the loaders ask the
// kit and never compare mission names. Kits live in tasks/missions/, one file each, listed once
// in tasks/missions/registry.cpp; the simulated world and scorer of a mission are its sim kit
// (sim/missions/), which the flight build never sees.
#pragma once
#include <memory>
#include <span>
#include <string>

#include "core/param_loader.hpp"
#include "core/params_box.hpp"
#include "pipelines/mission/mission.hpp"

namespace swiftlet::tasks {

struct FlightConfig;

// Inputs beyond IMU and pose that a mission's flight graph needs.
struct MissionNeeds {
  bool tag_detector = false;  // down-camera frames → tag detector → mission (F.2.2)
  bool rangefinder = false;   // range samples → mission
  bool gap_detector = false;  // forward-camera frames → gap detector → EKF (A.3.1)
  bool gap_sightings = false;  // forward-camera frames → gap detector (measuring the size) → mission (E.4.4)
  bool event_detector = false;  // event packets → asynchronous event detector (D.3.1)
  bool external_obstacles = false;  // obstacle detections bound from outside (Bindings::obstacle_detections)
  bool avoidance = false;       // the detections → obstacle avoidance → rate loop (D.3.2, the Dodge overlay)
  bool folding = false;         // arm targets → rate loop → ServoSink (App. E: the mission changes morphology)
};

struct MissionKit {
  const char* name;
  const char* section;                 // the mission's parameter section in the YAML
  const char* summary;                 // one line for listings
  ParamsBox (*make_params)();
  std::unique_ptr<mission::Mission> (*make)(const FlightConfig& cfg);
  MissionNeeds (*needs)(const FlightConfig& cfg) = nullptr;  // nullptr: IMU and pose only
  bool camera_perception = false;     // accepts perception.mode=camera
  // Reads the data files the parameters name; `report(key, what)` with top-level keys.
  void (*prepare)(FlightConfig& cfg, const std::string& base_dir, const ParamReport& report) = nullptr;
  // The detector sections it reads beyond the common ones ("gap", "gap_detector", "gap_pose",
  // "tag_detector", "tag_pose", "event_detector", "stereo_match", "avoidance"); another mission's
  // keys are errors, not silently ignored.
  std::span<const char* const> sections = {};
};

// The common case: a mission whose state machine is built from its parameter section alone.
template <class P>
ParamsBox params_of() {
  return ParamsBox::of<P>();
}
template <class M, class P>
std::unique_ptr<mission::Mission> mission_from_params(const FlightConfig& cfg);

}  // namespace swiftlet::tasks
