// SPDX-License-Identifier: Apache-2.0
// The YAML parameter loader (core/param_loader.hpp) as start-up runs it on a configuration file:
// YAML::Load of the bytes (a YAML error is the documented "bad YAML, exit 2"), a mapping at the
// top, then read_params into the flight graph's own FlightConfig (tasks/flight_config.hpp) of the
// mission the document names (whole, and its flight sections only, as onboard and replay read a
// mission file) and into a vehicle description. Whatever the text, the loader collects errors and never throws; a configuration
// it accepts prints, and its JSON (what a recording carries) reads back through the same loader
// without an error and to the same values.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "core/msg/vehicle.hpp"
#include "core/param_loader.hpp"
#include "tasks/flight_config.hpp"
#include "tasks/mission_kit.hpp"
#include "tests/fuzz/fuzz_check.hpp"

namespace {

using namespace swiftlet;

// The mission a file names (`mission: NAME`, as every mission and onboard file does), else the
// first whose section the document has, else the first.
const tasks::MissionKit& kit_for(const YAML::Node& root) {
  const YAML::Node named = root["mission"];
  if (named && named.IsScalar()) {
    if (const tasks::MissionKit* kit = tasks::find_mission_kit(named.Scalar())) return *kit;
  }
  for (const tasks::MissionKit* kit : tasks::mission_kits()) {
    if (root[kit->section]) return *kit;
  }
  return *tasks::mission_kits().front();
}

// P's JSON, read back into `fresh`, prints as `p` does.
template <class P> void json_round_trip(P& p, P fresh) {
  const std::string json = params_to_json(p).dump();
  YAML::Node again;
  try {
    again = YAML::Load(json);
  } catch (const YAML::Exception&) {
    FUZZ_CHECK(false);  // our own JSON is YAML
  }
  std::vector<std::string> errors;
  read_params(again, ParamOrigins{"json", {}}, fresh, errors);
  for (const auto& e : errors) std::fprintf(stderr, "%s\n", e.c_str());
  FUZZ_CHECK(errors.empty());
  FUZZ_CHECK(print_params(fresh) == print_params(p));
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception&) {
    return 0;
  }
  if (root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
  if (!root.IsMap()) return 0;  // "expected a mapping at the top level"

  const ParamOrigins origins{"fuzz.yaml", {}};
  const tasks::MissionKit& kit = kit_for(root);
  root.remove("mission");
  // Every key as it stands (the simulator's world sections are unknown keys here) ...
  tasks::FlightConfig strict = tasks::FlightConfig::for_mission(kit);
  std::vector<std::string> strict_errors;
  read_params(root, origins, strict, strict_errors);
  // ... and the flight graph's sections only, as onboard and replay read a mission file.
  tasks::FlightConfig cfg = tasks::FlightConfig::for_mission(kit);
  const nlohmann::json flight_keys = params_to_json(cfg);
  YAML::Node flight(YAML::NodeType::Map);
  for (const auto& kv : root) {
    if (kv.first.IsScalar() && flight_keys.contains(kv.first.Scalar())) flight[kv.first.Scalar()] = kv.second;
  }
  std::vector<std::string> errors;
  read_params(flight, origins, cfg, errors);

  msg::VehicleDescription vehicle;
  std::vector<std::string> vehicle_errors;
  read_params(root, origins, vehicle, vehicle_errors);
  if (vehicle_errors.empty()) {
    (void)print_params(vehicle);
    json_round_trip(vehicle, msg::VehicleDescription{});
    cfg.vehicle = vehicle;
  }
  if (errors.empty()) {
    (void)print_params(cfg);
    (void)cfg.morphology_error();
    json_round_trip(cfg, tasks::FlightConfig::for_mission(kit));
  }
  return 0;
}
