// SPDX-License-Identifier: Apache-2.0
// A sim-only task that scores a mission against ground truth and ends the run (stop flag); one
// per mission (hover_scorer_task, gap_scorer_task). The summary reads its verdict and metrics.
#pragma once
#include <string>

#include <nlohmann/json.hpp>

#include "core/task.hpp"

namespace swiftlet::tasks {

class ScorerTask : public Task {
 public:
  virtual bool success() const = 0;
  virtual std::string failure_reason() const = 0;  // empty on success
  virtual nlohmann::ordered_json metrics() const = 0;
};

}  // namespace swiftlet::tasks
