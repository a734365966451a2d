// SPDX-License-Identifier: Apache-2.0
// `swiftlet morph tradeoffs [--vehicle NAME|FILE] [--json] [--plot PNG]`: Sec. E.4.2's morphing
// trade-offs (Fig. E.5) for the thesis' X, T, H and O from the vehicle file's morphology model
// (control::morphology_tradeoff), as a table or one JSON object, and the radar chart drawn by
// tools/morph/plot_tradeoffs.py. Bad input: one line on stderr, exit 2.
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <numbers>
#include <string>
#include <tuple>
#include <type_traits>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/param_loader.hpp"
#include "pipelines/control/morphology_tradeoffs.hpp"
#include "tasks/cli/commands.hpp"

namespace swiftlet::cli {

namespace {

using Json = nlohmann::ordered_json;

double deg(double rad) { return rad * 180.0 / std::numbers::pi; }

}  // namespace

int run_morph(const MorphArgs& args) {
  namespace fs = std::filesystem;
  if (args.command != "tradeoffs") return bad_input("morph: unknown command '" + args.command + "'");
  const bool is_path = args.vehicle.find('/') != std::string::npos || fs::path(args.vehicle).extension() == ".yaml";
  const std::string path = is_path ? args.vehicle : config_dir() + "/vehicles/" + args.vehicle + ".yaml";
  if (!args.plot.empty() && fs::path(args.plot).extension() != ".png") {
    return bad_input("--plot: " + args.plot + ": expected a .png file");
  }
  YAML::Node root;
  std::string err;
  if (!load_yaml_file(path, root, err)) return bad_input(err);
  msg::VehicleDescription vehicle;
  std::vector<std::string> errors;
  read_params(root, ParamOrigins{path, {}}, vehicle, errors);
  if (!errors.empty()) return bad_input(errors.front());

  const auto& named = control::thesis_morphologies();
  std::array<control::MorphologyTradeoff, std::tuple_size_v<std::decay_t<decltype(named)>>> all;
  for (size_t i = 0; i < named.size(); ++i) all[i] = control::morphology_tradeoff(vehicle, named[i].theta_rad);
  const control::MorphologyTradeoff& x = all[0];  // X first
  if (!x.hover_feasible) return bad_input(path + ": the X morphology cannot hover within f_min_N..f_max_N");
  Json out = {{"vehicle", vehicle.name}, {"file", path}, {"morphologies", Json::array()}};
  for (size_t i = 0; i < all.size(); ++i) {
    const control::MorphologyTradeoff& t = all[i];
    const control::NormalizedTradeoff n = control::normalized_to(t, x);
    Json theta = Json::array(), hover = Json::array();
    for (double a : t.theta_rad) theta.push_back(deg(a));
    for (double f : t.hover_thrust_N) hover.push_back(f);
    out["morphologies"].push_back(
        {{"name", control::thesis_morphologies()[i].name},
         {"theta_deg", theta},
         {"hover_feasible", t.hover_feasible},
         {"hover_thrust_N", hover},
         {"alpha_max_x_radps2", t.alpha_max_x_radps2},
         {"alpha_max_y_radps2", t.alpha_max_y_radps2},
         {"size_x_m", t.size_x_m},
         {"size_y_m", t.size_y_m},
         {"hover_power", t.hover_power},
         {"normalized", {{"alpha_x", n.alpha_x}, {"alpha_y", n.alpha_y}, {"size_x", n.size_x}, {"size_y", n.size_y},
                         {"endurance", n.endurance}}}});
  }
  if (args.json) {
    std::cout << out.dump(1) << "\n";
  } else {
    std::printf("# %s (%s): Sec. E.4.2 trade-offs; 'vs X' as Fig. E.5 (size and power inverted: > 1 is better)\n",
                vehicle.name.c_str(), path.c_str());
    std::printf("%-3s %-24s %12s %12s %9s %9s %11s | %7s %7s %7s %7s %9s\n", "", "theta deg", "alpha_x r/s2",
                "alpha_y r/s2", "size_x m", "size_y m", "hover pwr", "ax/X", "ay/X", "sx/X", "sy/X", "endur/X");
    for (const Json& m : out["morphologies"]) {
      char theta[64];
      std::snprintf(theta, sizeof theta, "%.0f,%.0f,%.0f,%.0f", m["theta_deg"][0].get<double>(),
                    m["theta_deg"][1].get<double>(), m["theta_deg"][2].get<double>(), m["theta_deg"][3].get<double>());
      const Json& n = m["normalized"];
      std::printf("%-3s %-24s %12.1f %12.1f %9.3f %9.3f %11.2f | %7.2f %7.2f %7.2f %7.2f %9.2f\n",
                  m["name"].get<std::string>().c_str(), theta, m["alpha_max_x_radps2"].get<double>(),
                  m["alpha_max_y_radps2"].get<double>(), m["size_x_m"].get<double>(), m["size_y_m"].get<double>(),
                  m["hover_power"].get<double>(), n["alpha_x"].get<double>(), n["alpha_y"].get<double>(),
                  n["size_x"].get<double>(), n["size_y"].get<double>(), n["endurance"].get<double>());
    }
  }
  if (args.plot.empty()) return kExitOk;
  const fs::path png(args.plot);
  std::error_code ec;
  if (png.has_parent_path()) fs::create_directories(png.parent_path(), ec);
  fs::path spec = png;
  spec.replace_extension(".json");
  {
    std::ofstream f(spec);
    f << out.dump(1) << "\n";
    if (!f) return bad_input(spec.string() + ": cannot write");
  }
  const std::string script = tools_dir() + "/morph/plot_tradeoffs.py";
  if (!fs::exists(script)) return bad_input(script + ": missing");
  const int rc = spawn_and_wait({"/usr/bin/python3", script, spec.string(), "--out", png.string()});
  if (rc != 0) {
    std::cerr << "swiftlet: error: " << script << " exited with " << rc << " (the values are in " << spec.string() << ")\n";
    return rc == 2 ? kExitBadInput : kExitMissionFailed;
  }
  if (!args.json) std::printf("wrote %s (values: %s)\n", png.string().c_str(), spec.string().c_str());
  return kExitOk;
}

}  // namespace swiftlet::cli
