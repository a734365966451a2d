// SPDX-License-Identifier: Apache-2.0
// Faults injected into the flight graph's own computation (issue 12; in sim `fault.mpc_slow`,
// `fault.mpc_nan`, sim/faults.hpp), handed in through FlightGraph::Bindings as plain windows of
// the runtime's time: the MPC burns extra CPU time (a slow solve: its overruns make a deadline
// storm) or returns a non-finite command. Onboard: none.
#pragma once
#include <cstdint>

namespace swiftlet::tasks {

struct ComputeFaults {
  struct Window {
    int64_t from_ns = 0;
    int64_t to_ns = 0;  // empty window: never
    bool active(int64_t t_ns) const { return t_ns >= from_ns && t_ns < to_ns; }
  };
  Window mpc_slow;
  int64_t mpc_slow_extra_ns = 0;  // CPU time burnt per MPC step in mpc_slow
  Window mpc_nan;
};

}  // namespace swiftlet::tasks
