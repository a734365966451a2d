// SPDX-License-Identifier: Apache-2.0
// The worlds the simulator flies the missions in: one per flight kit (tasks/missions/).
#include "sim/missions/sim_kit.hpp"

#define SWIFTLET_SIM_KITS(X) X(hover) X(gap) X(pampc_circle) X(pampc_hover_to_hover) X(pampc_darkness) X(track) X(landing) X(dodge) X(fold_hover) X(fold_circle) X(fold_gap) X(tour)

namespace swiftlet::sim {

namespace kits {
#define SWIFTLET_DECLARE_KIT(name) extern const SimKit name;
SWIFTLET_SIM_KITS(SWIFTLET_DECLARE_KIT)
#undef SWIFTLET_DECLARE_KIT
}  // namespace kits

const std::vector<const SimKit*>& sim_kits() {
#define SWIFTLET_KIT_ENTRY(name) &kits::name,
  static const std::vector<const SimKit*> kKits{SWIFTLET_SIM_KITS(SWIFTLET_KIT_ENTRY)};
#undef SWIFTLET_KIT_ENTRY
  return kKits;
}

const SimKit* find_sim_kit(const std::string& name) {
  for (const SimKit* k : sim_kits()) {
    if (name == k->name) return k;
  }
  return nullptr;
}

}  // namespace swiftlet::sim
