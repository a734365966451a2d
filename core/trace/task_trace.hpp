// SPDX-License-Identifier: Apache-2.0
// A task's handle on its trace track, held by the Task and driven by the runtime: the runtime
// opens a slice with the wall time it already took, the task's stages are stamped with the wall
// clock when they happen (one vDSO read, ~25 ns, only while tracing), at least 1 ns after the
// previous event of the slice, and the runtime closes the slice after its last stage.
// Stamping at the slice's start instead (an older design, free of clock reads) broke flows: an
// on-data task that drains its input for a while pops a sample published after its slice began,
// and its stage came out older than the producer's, so the flow seemed to start at the consumer.
#pragma once
#include <algorithm>
#include <bit>
#include <cstdint>

#include "core/clock.hpp"
#include "core/trace/event.hpp"
#include "core/trace/trace_buffer.hpp"

namespace swiftlet::trace {

class TaskTrace {
 public:
  bool active() const { return buffer_ != nullptr; }
  // The wall clock stages are stamped with. A clock that reads 0 stamps them at the slice's
  // begin + 1, 2, ... ns (tests with synthetic slice times).
  using WallClock = int64_t (*)();
  // Wiring time; buffer == nullptr detaches.
  void attach(TraceBuffer* buffer, uint16_t track_id, uint16_t slice_name_id,
              WallClock wall_clock = &monotonic_now_ns) {
    buffer_ = buffer;
    track_id_ = track_id;
    slice_name_id_ = slice_name_id;
    wall_clock_ = wall_clock;
  }
  uint16_t track_id() const { return track_id_; }

  // Hot path (only when active()).
  // task_time_ns: the runtime's time of the step (the Tick's now_ns: sim time in lockstep).
  void begin_slice(int64_t wall_ns, int64_t task_time_ns = 0) {
    begin_ns_ = wall_ns;
    task_time_ns_ = task_time_ns;
    last_ns_ = wall_ns;
  }
  void stage(uint16_t name_id, uint64_t trace_id) {
    buffer_->push(Event{next_stamp(), 0, trace_id, name_id, track_id_, static_cast<uint8_t>(EventKind::kStage)});
  }
  void counter(uint16_t name_id, double value) {
    buffer_->push(Event{next_stamp(), 0, std::bit_cast<uint64_t>(value), name_id, track_id_,
                        static_cast<uint8_t>(EventKind::kCounter)});
  }
  void end_slice(int64_t wall_end_ns) {
    const int64_t dur = std::max(wall_end_ns, last_ns_ + 1) - begin_ns_;
    buffer_->push(Event{begin_ns_, dur, static_cast<uint64_t>(std::max<int64_t>(task_time_ns_, 0)), slice_name_id_,
                        track_id_, static_cast<uint8_t>(EventKind::kSlice)});
  }

 private:
  TraceBuffer* buffer_ = nullptr;
  WallClock wall_clock_ = &monotonic_now_ns;
  int64_t begin_ns_ = 0;
  int64_t task_time_ns_ = 0;
  int64_t last_ns_ = 0;  // the slice's newest stamp

  int64_t next_stamp() {
    last_ns_ = std::max(wall_clock_(), last_ns_ + 1);
    return last_ns_;
  }
  uint16_t track_id_ = 0;
  uint16_t slice_name_id_ = 0;
};

}  // namespace swiftlet::trace
