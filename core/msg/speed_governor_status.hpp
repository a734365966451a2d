// SPDX-License-Identifier: Apache-2.0
// The speed governor's state at each mission step (App. C, ours; pipelines/mission/speed_governor):
// the measured latency it saw, the τ it used, the model's safe speed v̄ (C.9) and the cap it put on
// the cruise. Recorded on /speed_governor so a log shows why a flight slowed down; JSON has no
// infinity, so "no cap yet" is null there.
#pragma once
#include <cstdint>
#include <limits>

#include "core/msg/header.hpp"

namespace swiftlet::msg {

struct SpeedGovernorStatus {
  Header header;
  uint64_t samples = 0;      // latency samples in the window
  double latency_q_s = 0.0;  // the window's quantile of the measured latency
  double tau_s = 0.0;        // plus the sensor latency: the model's τ
  double v_bar_mps = std::numeric_limits<double>::infinity();
  double cap_mps = std::numeric_limits<double>::infinity();
};

}  // namespace swiftlet::msg
