// SPDX-License-Identifier: Apache-2.0
#include "sim/sim_config.hpp"

#include "core/param_loader.hpp"
#include "sim/missions/sim_kit.hpp"
#include "tasks/mission_kit.hpp"

namespace swiftlet::sim {

nlohmann::json sim_config_to_json(const SimConfig& cfg) {
  SimConfig copy = cfg;
  return {{"mission", cfg.mission()}, {"config", params_to_json(copy)}, {"vehicle", params_to_json(copy.flight.vehicle)}};
}

bool load_sim_config(const std::string& config_dir, const std::string& mission, const std::string& config_file,
                     const std::vector<std::string>& sets, SimConfig& out, std::vector<std::string>& errors) {
  const tasks::MissionKit* kit = tasks::find_mission_kit(mission);
  if (kit == nullptr || find_sim_kit(mission) == nullptr) {
    errors.push_back("unknown mission '" + mission + "' (known: " + tasks::mission_names() + ")");
    return false;
  }
  out = SimConfig{};
  out.flight = tasks::FlightConfig::for_mission(*kit);
  const std::string mission_file = config_file.empty() ? config_dir + "/missions/" + mission + ".yaml" : config_file;
  YAML::Node root;
  std::string err;
  if (!load_yaml_file(mission_file, root, err)) {
    errors.push_back(err);
    return false;
  }
  ParamOrigins origins{mission_file, {}};
  std::vector<std::string> vehicle_sets;
  for (const auto& s : sets) {
    if (s.rfind("vehicle.", 0) == 0) {
      vehicle_sets.push_back(s.substr(8));
    } else if (!apply_override(root, s, origins, err)) {
      errors.push_back(err);
    }
  }
  read_params(root, origins, out, errors);
  tasks::prepare_flight_config(out.flight, config_dir + "/missions", origins, errors);

  const std::string vehicle_path = config_dir + "/vehicles/" + out.flight.vehicle_file + ".yaml";
  YAML::Node vroot;
  if (!load_yaml_file(vehicle_path, vroot, err)) {
    errors.push_back(err + " (vehicle_file '" + out.flight.vehicle_file + "' named in " + mission_file + ")");
    return false;
  }
  ParamOrigins vorigins{vehicle_path, {}};
  for (const auto& s : vehicle_sets) {
    if (!apply_override(vroot, s, vorigins, err)) errors.push_back(err);
  }
  // Prefix the override origins so messages show the key as typed.
  for (auto& [key, origin] : vorigins.overrides) origin.replace(0, 6, "--set vehicle.");
  read_params(vroot, vorigins, out.flight.vehicle, errors);
  return errors.empty();
}

}  // namespace swiftlet::sim
