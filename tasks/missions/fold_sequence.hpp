// SPDX-License-Identifier: Apache-2.0
// The folding missions' `sequence` key: space-separated morphologies resolved against the
// vehicle's servo range; the k-th random one is drawn from the run's seed and k, so a run's
// morphologies are its seed's. Throws std::runtime_error (exit 2) naming `key` on bad input.
#pragma once
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "pipelines/control/morphologies.hpp"
#include "pipelines/mission/fold_hover_mission.hpp"
#include "tasks/flight_config.hpp"

namespace swiftlet::tasks {

inline std::vector<mission::FoldPhase> fold_phases(const FlightConfig& cfg, const std::string& sequence,
                                                   const std::string& key) {
  std::vector<mission::FoldPhase> phases;
  std::istringstream items(sequence);
  std::string item;
  while (items >> item) {
    control::MorphologySpec spec;
    std::string error;
    if (!control::parse_morphology(item, cfg.vehicle, spec, error)) throw std::runtime_error(key + ": " + error);
    const auto theta = control::resolve_morphology(spec, cfg.vehicle, cfg.seed * 0x9E3779B97F4A7C15ULL + phases.size());
    if (!theta) throw std::runtime_error(key + ": no random morphology lets vehicle '" + cfg.vehicle.name + "' hover");
    phases.push_back({item, *theta});
  }
  if (phases.empty()) throw std::runtime_error(key + ": names no morphology");
  return phases;
}

}  // namespace swiftlet::tasks
