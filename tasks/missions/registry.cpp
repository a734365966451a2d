// SPDX-License-Identifier: Apache-2.0
// The missions the flight graph flies: a new mission is one kit file in this folder and one
// name in this list (and, to fly it in the simulator, a world in sim/missions/).
#include "tasks/flight_config.hpp"
#include "tasks/mission_kit.hpp"

#define SWIFTLET_MISSION_KITS(X) X(hover) X(gap) X(pampc_circle) X(pampc_hover_to_hover) X(pampc_darkness) X(track) X(landing) X(dodge) X(fold_hover) X(fold_circle) X(fold_gap) X(tour)

namespace swiftlet::tasks {

namespace kits {
#define SWIFTLET_DECLARE_KIT(name) extern const MissionKit name;
SWIFTLET_MISSION_KITS(SWIFTLET_DECLARE_KIT)
#undef SWIFTLET_DECLARE_KIT
}  // namespace kits

const std::vector<const MissionKit*>& mission_kits() {
#define SWIFTLET_KIT_ENTRY(name) &kits::name,
  static const std::vector<const MissionKit*> kKits{SWIFTLET_MISSION_KITS(SWIFTLET_KIT_ENTRY)};
#undef SWIFTLET_KIT_ENTRY
  return kKits;
}

}  // namespace swiftlet::tasks
