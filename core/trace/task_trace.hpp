// SPDX-License-Identifier: Apache-2.0
// A task's handle on its trace track, held by the Task and driven by the runtime: the runtime
// opens a slice with the wall time it already took, the task's stages are stamped at the slice
// begin + an ordinal (1, 2, ... ns) so they fall inside the enclosing slice without another
// clock read, and the runtime closes the slice (at least ordinal + 1 ns long, so it contains them).
#pragma once
#include <algorithm>
#include <bit>
#include <cstdint>

#include "core/trace/event.hpp"
#include "core/trace/trace_buffer.hpp"

namespace swiftlet::trace {

class TaskTrace {
 public:
  bool active() const { return buffer_ != nullptr; }
  // Wiring time; buffer == nullptr detaches.
  void attach(TraceBuffer* buffer, uint16_t track_id, uint16_t slice_name_id) {
    buffer_ = buffer;
    track_id_ = track_id;
    slice_name_id_ = slice_name_id;
  }
  uint16_t track_id() const { return track_id_; }

  // Hot path (only when active()).
  // task_time_ns: the runtime's time of the step (the Tick's now_ns: sim time in lockstep).
  void begin_slice(int64_t wall_ns, int64_t task_time_ns = 0) {
    begin_ns_ = wall_ns;
    task_time_ns_ = task_time_ns;
    ordinal_ = 0;
  }
  void stage(uint16_t name_id, uint64_t trace_id) {
    ++ordinal_;
    buffer_->push(Event{begin_ns_ + ordinal_, 0, trace_id, name_id, track_id_, static_cast<uint8_t>(EventKind::kStage)});
  }
  void counter(uint16_t name_id, double value) {
    ++ordinal_;
    buffer_->push(Event{begin_ns_ + ordinal_, 0, std::bit_cast<uint64_t>(value), name_id, track_id_,
                        static_cast<uint8_t>(EventKind::kCounter)});
  }
  void end_slice(int64_t wall_end_ns) {
    const int64_t dur = std::max(wall_end_ns - begin_ns_, ordinal_ + 1);
    buffer_->push(Event{begin_ns_, dur, static_cast<uint64_t>(std::max<int64_t>(task_time_ns_, 0)), slice_name_id_,
                        track_id_, static_cast<uint8_t>(EventKind::kSlice)});
  }

 private:
  TraceBuffer* buffer_ = nullptr;
  int64_t begin_ns_ = 0;
  int64_t task_time_ns_ = 0;
  int64_t ordinal_ = 0;
  uint16_t track_id_ = 0;
  uint16_t slice_name_id_ = 0;
};

}  // namespace swiftlet::trace
