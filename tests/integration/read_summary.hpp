// SPDX-License-Identifier: Apache-2.0
// Reads a run's summary.json and fails the test on a metric its mission's scorer does not
// document (sim/scorers/metric_doc.hpp): every lockstep mission test keeps the glossary complete.
// It also fails on a flight task's heap allocation after its start-up (tasks.NAME.allocations,
// core/heap.hpp): every mission test is a guard of the allocation-free real-time path. The file
// writers (recorder, trace writer: TaskSpec::io) allocate by design and are not checked.
#pragma once
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "sim/missions/sim_kit.hpp"
#include "../support/run_swiftlet.hpp"

namespace swiftlet::testing {

inline nlohmann::json read_summary(const std::filesystem::path& dir) {
  const nlohmann::json s = read_json(dir / "summary.json");
  // Not s.value("mission", ""): GCC 12 sees a null dereference in nlohmann's string conversion
  // once it is inlined here (-Wnull-dereference under -Werror).
  const auto found = s.find("mission");
  const std::string* name = found != s.end() ? found->get_ptr<const std::string*>() : nullptr;
  const std::string mission = name != nullptr ? *name : std::string();
  const sim::SimKit* kit = sim::find_sim_kit(mission);
  if (kit == nullptr) {
    ADD_FAILURE() << dir << ": summary of unknown mission '" << mission << "'";
    return s;
  }
  for (const std::string& key : sim::undocumented_metrics(nlohmann::ordered_json(s["metrics"]), kit->metric_docs())) {
    ADD_FAILURE() << mission << " writes metric '" << key << "' that its scorer's metric_docs() does not describe";
  }
  for (const auto& [task, t] : s["tasks"].items()) {
    if (t.contains("allocations") && !t["allocations"].is_null() && !t.value("io", false)) {
      EXPECT_EQ(t["allocations"].get<uint64_t>(), 0u)
          << mission << ": task '" << task << "' allocated on the heap after its start-up (find where with "
          << "SWIFTLET_HEAP_TRAP=" << task << " under gdb)";
    }
  }
  return s;
}

}  // namespace swiftlet::testing
