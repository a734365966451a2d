// SPDX-License-Identifier: Apache-2.0
#include "sim/sim_config.hpp"

#include <filesystem>
#include <utility>

#include "core/param_loader.hpp"
#include "sim/missions/sim_kit.hpp"
#include "tasks/mission_kit.hpp"

namespace swiftlet::sim {

nlohmann::json sim_config_to_json(const SimConfig& cfg) {
  SimConfig copy = cfg;
  return {{"mission", cfg.mission()}, {"config", params_to_json(copy)}, {"vehicle", params_to_json(copy.flight.vehicle)}};
}

namespace {

// The missions whose flight or world reads `section` (for the message when another mission's
// key is given).
std::string readers_of(const std::string& section) {
  std::string list;
  const auto add = [&](const char* name) {
    if (list.find(name) == std::string::npos) list += (list.empty() ? "" : ", ") + std::string(name);
  };
  for (const tasks::MissionKit* k : tasks::mission_kits()) {
    if (section == k->section) add(k->name);
    for (const char* s : k->sections) {
      if (section == s) add(k->name);
    }
  }
  for (const SimKit* k : sim_kits()) {
    for (const char* s : k->sections) {
      if (section == s) add(k->name);
    }
  }
  return list;
}

}  // namespace

bool load_sim_config(const std::string& config_dir, const std::string& mission, const std::string& config_file,
                     const std::vector<std::string>& sets, SimConfig& out, std::vector<std::string>& errors) {
  const tasks::MissionKit* kit = tasks::find_mission_kit(mission);
  if (kit == nullptr || find_sim_kit(mission) == nullptr) {
    errors.push_back("unknown mission '" + mission + "' (known: " + tasks::mission_names() + ")");
    return false;
  }
  out = SimConfig{};
  out.flight = tasks::FlightConfig::for_mission(*kit);
  out.world_sections = find_sim_kit(mission)->sections;
  const std::string mission_file = config_file.empty() ? config_dir + "/missions/" + mission + ".yaml" : config_file;
  YAML::Node root;
  std::string err;
  if (!load_yaml_file(mission_file, root, err)) {
    errors.push_back(err);
    return false;
  }
  ParamOrigins origins{mission_file, {}};
  // A mission file names its mission: a copy of another mission's file, or an empty one, is not
  // silently flown with this mission's defaults.
  const YAML::Node named = static_cast<const YAML::Node&>(root)["mission"];
  if (!named) {
    errors.push_back(mission_file + ": key 'mission': missing (a mission file names its mission: 'mission: " + mission +
                     "')");
  } else if (!named.IsScalar() || named.Scalar() != mission) {
    errors.push_back(mission_file + ": key 'mission': this is a '" + (named.IsScalar() ? named.Scalar() : "?") +
                     "' configuration, not '" + mission + "'");
  }
  root.remove("mission");
  std::vector<std::string> vehicle_sets;
  for (const auto& s : sets) {
    if (s.rfind("vehicle.", 0) == 0) {
      vehicle_sets.push_back(s.substr(8));
    } else if (!apply_override(root, s, origins, err)) {
      errors.push_back(err);
    }
  }
  // Another mission's sections are named as such (the reader would only say "unknown key").
  const nlohmann::json known = params_to_json(out);
  const auto section_origin = [&](const std::string& key) {
    std::string origin = origins.where(key);
    for (const auto& [path, set] : origins.overrides) {
      if (path.rfind(key + ".", 0) == 0) origin = set;  // the --set that made the section
    }
    return origin;
  };
  std::vector<std::string> foreign;
  for (const auto& kv : root) {
    const std::string key = kv.first.Scalar();
    const std::string readers = known.contains(key) ? "" : readers_of(key);
    if (readers.empty()) continue;
    errors.push_back(section_origin(key) + ": key '" + key + "': mission '" + mission + "' does not read it (" +
                     readers + (readers.find(',') == std::string::npos ? " does)" : " do)"));
    foreign.push_back(key);
  }
  for (const auto& key : foreign) root.remove(key);
  // A section every mission reads may hold keys only some missions read (fault: landing's and
  // tour's down-camera blackout): those are named the same way.
  for (const auto& kv : root) {
    const std::string key = kv.first.Scalar();
    if (!known.contains(key) || !known[key].is_object() || !kv.second.IsMap() || out.reads(key.c_str())) continue;
    const std::string readers = readers_of(key);
    // Only when this mission is not one of those readers (a mission's own section is not a world section).
    if (readers.empty() || (", " + readers + ",").find(", " + mission + ",") != std::string::npos) continue;
    std::vector<std::string> theirs;
    for (const auto& sub : kv.second) {
      const std::string path = key + "." + sub.first.Scalar();
      if (known[key].contains(sub.first.Scalar())) continue;
      errors.push_back(section_origin(path) + ": key '" + path + "': mission '" + mission + "' does not read it (" +
                       readers + (readers.find(',') == std::string::npos ? " does)" : " do)"));
      theirs.push_back(sub.first.Scalar());
    }
    for (const auto& sub : theirs) root[key].remove(sub);
  }
  // The sensors are the vehicle's (msg::VehicleDescription): their sections in a mission say where
  // they belong, naming the vehicle file once the mission's vehicle_file has been read.
  std::vector<std::pair<std::string, const char*>> vehicle_sensors;
  for (const auto& [key, what] : {std::pair{"imu", "the IMU"}, std::pair{"pose_sensor", "the pose sensor"}}) {
    if (!root[key]) continue;
    vehicle_sensors.emplace_back(key, what);
    root.remove(key);
  }
  read_params(root, origins, out, errors);
  for (const auto& [key, what] : vehicle_sensors) {
    errors.push_back(section_origin(key) + ": key '" + key + "': " + what + " is the vehicle's: its section is in " +
                     "config/vehicles/" + out.flight.vehicle_file + ".yaml (or --set vehicle." + key + ".KEY=VALUE)");
  }
  // A relative data file (track.file) is relative to the configuration file that names it.
  const std::string base_dir = std::filesystem::path(mission_file).parent_path().string();
  tasks::prepare_flight_config(out.flight, base_dir.empty() ? "." : base_dir, origins, errors);

  if (!tasks::load_vehicle_file(config_dir, out.flight.vehicle_file, vehicle_sets, mission_file, out.flight.vehicle,
                                errors)) {
    return false;
  }
  // The initial morphology is checked against this vehicle's servo range; a random one is drawn
  // from the run's seed when the world is built (SimGraph).
  if (const std::string e = out.flight.morphology_error(); !e.empty()) {
    errors.push_back(origins.where("morphology") + ": key 'morphology': " + e);
  }
  return errors.empty();
}

}  // namespace swiftlet::sim
