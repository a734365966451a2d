// SPDX-License-Identifier: Apache-2.0
// One trace record (DESIGN §4): a slice is one task execution (wall begin + duration), a stage
// is one pipeline stage of a sample (trace_id) recorded inside a slice. 32 bytes, trivially
// copyable, so recording is a plain copy into a ring. Flow start/step/end are not recorded:
// the writer derives them from the time order of a trace_id's stages (see chrome_trace_writer).
// A counter is one sample of a named value (a governor's cap, say), drawn as a track of its own.
#pragma once
#include <cstdint>
#include <type_traits>

namespace swiftlet::trace {

enum class EventKind : uint8_t { kSlice = 0, kStage = 1, kCounter = 2 };

struct Event {
  int64_t ts_ns = 0;      // monotonic wall time
  int64_t dur_ns = 0;     // slices only
  uint64_t trace_id = 0;  // stages: the sample's id (0 = not part of a flow); slices: the task's
                          // time in ns (sim time in lockstep), so a trace lines up with its MCAP;
                          // counters: the value, a double's bits
  uint16_t name_id = 0;   // interned name (task name for slices, stage name for stages)
  uint16_t track_id = 0;
  uint8_t kind = 0;       // EventKind
};
static_assert(std::is_trivially_copyable_v<Event> && sizeof(Event) == 32);

}  // namespace swiftlet::trace
