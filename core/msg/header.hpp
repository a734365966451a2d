// SPDX-License-Identifier: Apache-2.0
// Every message starts with this header (DESIGN §3). stamp_ns is the time the data refers to
// (sample time, in the runtime's clock); seq lets a reader see gaps; trace_id follows a sample
// through the pipeline to the command it caused; wall_ns is the monotonic wall time at which the
// originating sample entered the system, used only for latency statistics, never for control.
#pragma once
#include <cstdint>

namespace swiftlet::msg {

struct Header {
  int64_t stamp_ns = 0;
  uint64_t seq = 0;
  uint64_t trace_id = 0;
  int64_t wall_ns = 0;
};

}  // namespace swiftlet::msg
