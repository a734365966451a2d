// SPDX-License-Identifier: Apache-2.0
// fold_gap.force_morphology (in `fold_gap` and in `tour`'s gap leg): the text resolved against the
// vehicle, or nullopt when empty (the mission chooses). A bad value is a configuration error.
#pragma once
#include <array>
#include <optional>
#include <stdexcept>
#include <string>

#include "core/msg/vehicle.hpp"
#include "pipelines/control/morphologies.hpp"

namespace swiftlet::tasks::kits {

inline std::optional<std::array<double, 4>> forced_morphology(const std::string& text, const msg::VehicleDescription& vehicle) {
  if (text.empty()) return std::nullopt;
  control::MorphologySpec forced;
  std::string error;
  if (!control::parse_morphology(text, vehicle, forced, error) || forced.random) {
    throw std::runtime_error("fold_gap.force_morphology: " + (error.empty() ? "random is not a morphology to force" : error));
  }
  return forced.theta_rad;
}

}  // namespace swiftlet::tasks::kits
