// SPDX-License-Identifier: Apache-2.0
// The tracer (DESIGN §4): owns one TraceBuffer per track (a task, i.e. a thread in the real-time
// runtime, a tid in the trace), all allocated at wiring. Runtimes record one slice per task
// execution into it (RuntimeBase::set_tracer), tasks record stages (Task::trace_stage); a
// ChromeTraceWriter drains it. Names of stages that end a flow (e.g. "motor_command") are set here.
#pragma once
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "core/trace/name_table.hpp"
#include "core/trace/trace_buffer.hpp"

namespace swiftlet::trace {

class Tracer {
 public:
  static constexpr size_t kDefaultEventsPerTrack = 8192;  // 256 KiB per track

  explicit Tracer(size_t events_per_track = kDefaultEventsPerTrack);
  Tracer(const Tracer&) = delete;
  Tracer& operator=(const Tracer&) = delete;

  // Wiring time. Adds a track named `name` and returns its id (tracks are numbered 0, 1, ...).
  uint16_t add_track(std::string_view name);
  static uint16_t intern(std::string_view name) { return trace::intern(name); }
  // Stages with this name end their trace_id's flow.
  void add_terminal_stage(uint16_t name_id);
  bool is_terminal(uint16_t name_id) const;

  size_t track_count() const { return tracks_.size(); }
  TraceBuffer& buffer(uint16_t track_id) { return *tracks_.at(track_id).buffer; }
  const std::string& track_name(uint16_t track_id) const { return tracks_.at(track_id).name; }
  uint64_t dropped(uint16_t track_id) const { return tracks_.at(track_id).buffer->dropped(); }
  uint64_t dropped_total() const;
  // Monotonic time of construction: trace timestamps are written relative to it.
  int64_t epoch_ns() const { return epoch_ns_; }
  size_t events_per_track() const { return events_per_track_; }

 private:
  struct Track {
    std::string name;
    std::unique_ptr<TraceBuffer> buffer;
  };
  size_t events_per_track_;
  int64_t epoch_ns_;
  std::vector<Track> tracks_;
  std::vector<uint16_t> terminal_;
};

}  // namespace swiftlet::trace
