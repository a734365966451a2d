// SPDX-License-Identifier: Apache-2.0
#include "tasks/sim_config.hpp"

#include <algorithm>
#include <filesystem>
#include <numbers>

#include "core/msg/gravity.hpp"
#include "core/param_loader.hpp"
#include "tasks/trajectory_file.hpp"

namespace swiftlet::tasks {

const std::vector<std::string>& known_missions() {
  static const std::vector<std::string> kMissions{"hover", "gap", "pampc_circle", "pampc_hover_to_hover",
                                                  "pampc_darkness", "track", "landing"};
  return kMissions;
}

namespace {

void check_sim_config(const SimConfig& cfg, const ParamOrigins& origins, std::vector<std::string>& errors) {
  if (cfg.mpc.model.horizon_n != control::pampc::kHorizon) {
    errors.push_back(origins.where("mpc.model.horizon_n") + ": key 'mpc.model.horizon_n': must be " +
                     std::to_string(control::pampc::kHorizon) + " (the horizon the solver is compiled for)");
  }
  if (cfg.perception.mode == PerceptionParams::Mode::Camera && cfg.mission != "gap") {
    errors.push_back(origins.where("perception.mode") +
                     ": key 'perception.mode': 'camera' is the gap mission's (gap detection from the fisheye); "
                     "mission '" + cfg.mission + "' takes 'oracle'");
  }
  const double circle_m = 2.0 * std::numbers::pi * cfg.circle.radius_m * cfg.circle.laps;
  if (circle_m < cfg.circle.speed_mps * cfg.circle.ramp_s) {
    errors.push_back(origins.where("circle.ramp_s") + ": key 'circle.ramp_s': the speed ramps (" +
                     std::to_string(cfg.circle.speed_mps * cfg.circle.ramp_s) + " m) exceed the laps' " +
                     std::to_string(circle_m) + " m");
  }
  const auto& dk = cfg.darkness;
  if (2.0 * dk.corner_m > std::min(dk.sides_m.x(), dk.sides_m.y())) {
    errors.push_back(origins.where("darkness.corner_m") +
                     ": key 'darkness.corner_m': turns must fit the sides (at most half the shorter side)");
  }
  std::string key, what;
  if (!msg::check_gap_description(cfg.gap, key, what)) {
    errors.push_back(origins.where("gap." + key) + ": key 'gap." + key + "': " + what);
  }
  if (cfg.plant.step_s != 1e-3) {
    errors.push_back(origins.where("plant.step_s") +
                     ": key 'plant.step_s': must be 0.001 (the plant task runs on the 1 kHz base tick)");
  }
}

void check_vehicle(const msg::VehicleDescription& v, const ParamOrigins& origins, std::vector<std::string>& errors) {
  if (v.f_max_N <= v.f_min_N) errors.push_back(origins.where("f_max_N") + ": key 'f_max_N': must exceed f_min_N");
  if (4.0 * v.f_max_N <= v.total_mass_kg() * kGravity_mps2) {
    errors.push_back(origins.where("f_max_N") + ": key 'f_max_N': four rotors cannot lift the vehicle's " +
                     std::to_string(v.total_mass_kg()) + " kg");
  }
}

// Data files a mission reads at start-up: the `track` mission's trajectory. A relative track.file
// is resolved against base_dir and stored absolute, so a recording's /config finds it again.
void load_mission_files(SimConfig& cfg, const std::string& base_dir, const ParamOrigins& origins,
                        std::vector<std::string>& errors) {
  if (cfg.mission != "track") return;
  if (cfg.track.file.empty()) {
    errors.push_back(origins.where("track.file") + ": key 'track.file': the track mission needs a trajectory file");
    return;
  }
  std::filesystem::path path(cfg.track.file);
  if (path.is_relative()) path = std::filesystem::path(base_dir) / path;
  cfg.track.file = std::filesystem::absolute(path).lexically_normal().string();
  std::string err;
  if (!load_tum_trajectory(cfg.track.file, cfg.track_trajectory, err)) {
    errors.push_back(origins.where("track.file") + ": key 'track.file': " + err);
    return;
  }
  if (!mission::track_window_fits(cfg.track, cfg.track_trajectory)) {
    errors.push_back(origins.where("track.track_s") + ": key 'track.track_s': start_s + track_s + window_s (" +
                     std::to_string(cfg.track.start_s + cfg.track.track_s + cfg.track.window_s) +
                     " s) runs past the trajectory's " +
                     std::to_string(cfg.track_trajectory.t_end() - cfg.track_trajectory.t_begin()) + " s");
  }
}

}  // namespace

nlohmann::json sim_config_to_json(const SimConfig& cfg) {
  SimConfig copy = cfg;
  return {{"mission", cfg.mission}, {"config", params_to_json(copy)}, {"vehicle", params_to_json(copy.vehicle)}};
}

bool sim_config_from_json(const nlohmann::json& j, const std::string& origin, const std::vector<std::string>& sets,
                          SimConfig& out, std::vector<std::string>& errors) {
  if (!j.is_object() || !j.contains("mission") || !j["mission"].is_string() || !j.contains("config") ||
      !j.contains("vehicle")) {
    errors.push_back(origin + ": expected {mission, config, vehicle}");
    return false;
  }
  out = SimConfig{};
  out.mission = j["mission"].get<std::string>();
  ParamOrigins origins{origin, {}};
  // JSON is YAML: the recorded parameters read back through the same validated loader, with
  // --set overrides applied on top exactly as for `swiftlet sim` ("vehicle." keys included).
  try {
    YAML::Node root = YAML::Load(j["config"].dump());
    root["vehicle"] = YAML::Load(j["vehicle"].dump());
    std::string err;
    for (const auto& s : sets) {
      if (!apply_override(root, s, origins, err)) errors.push_back(err);
    }
    const YAML::Node vehicle = root["vehicle"];
    root.remove("vehicle");
    read_params(root, origins, out, errors);
    read_params(vehicle, origins, out.vehicle, errors, "vehicle.");
  } catch (const YAML::Exception& e) {
    errors.push_back(origin + ": " + e.msg);
  }
  check_sim_config(out, origins, errors);
  check_vehicle(out.vehicle, origins, errors);
  load_mission_files(out, ".", origins, errors);
  return errors.empty();
}

bool load_sim_config(const std::string& config_dir, const std::string& mission, const std::string& config_file,
                     const std::vector<std::string>& sets, SimConfig& out, std::vector<std::string>& errors) {
  const auto& missions = known_missions();
  if (std::find(missions.begin(), missions.end(), mission) == missions.end()) {
    std::string list;
    for (const auto& m : missions) list += (list.empty() ? "" : ", ") + m;
    errors.push_back("unknown mission '" + mission + "' (known: " + list + ")");
    return false;
  }
  out = SimConfig{};
  out.mission = mission;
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
  check_sim_config(out, origins, errors);
  load_mission_files(out, config_dir + "/missions", origins, errors);

  const std::string vehicle_path = config_dir + "/vehicles/" + out.vehicle_file + ".yaml";
  YAML::Node vroot;
  if (!load_yaml_file(vehicle_path, vroot, err)) {
    errors.push_back(err + " (vehicle_file '" + out.vehicle_file + "' named in " + mission_file + ")");
    return false;
  }
  ParamOrigins vorigins{vehicle_path, {}};
  for (const auto& s : vehicle_sets) {
    if (!apply_override(vroot, s, vorigins, err)) errors.push_back(err);
  }
  // Prefix the override origins so messages show the key as typed.
  for (auto& [key, origin] : vorigins.overrides) origin.replace(0, 6, "--set vehicle.");
  read_params(vroot, vorigins, out.vehicle, errors);
  check_vehicle(out.vehicle, vorigins, errors);
  return errors.empty();
}

}  // namespace swiftlet::tasks
