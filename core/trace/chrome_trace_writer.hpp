// SPDX-License-Identifier: Apache-2.0
// Drains a Tracer and streams Chrome Trace Event JSON (opens in ui.perfetto.dev, DESIGN §4):
// "X" per slice (tid = track), "i" per stage, thread_name metadata per track, and flow events
// s/t/f per trace_id (first stage starts, later ones step, a terminal stage ends, "bp":"e").
// Not real-time (allocates, does I/O): call drain() from a low-priority task and close() once.
#pragma once
#include <cstdint>
#include <cstdio>
#include <string>
#include <unordered_map>
#include <vector>

#include "core/msg/time.hpp"
#include "core/trace/event.hpp"
#include "core/trace/tracer.hpp"

namespace swiftlet::trace {

class ChromeTraceWriter {
 public:
  // Flow roles come from the time order of a trace_id's stages, but rings are drained one after
  // another: a stage recorded just before a drain on one track can be read after a later stage
  // on another. drain() therefore writes only events older than now - holdback.
  static constexpr int64_t kDefaultHoldbackNs = 100 * kNsPerMs;

  explicit ChromeTraceWriter(Tracer& tracer, int64_t holdback_ns = kDefaultHoldbackNs);
  ~ChromeTraceWriter();
  ChromeTraceWriter(const ChromeTraceWriter&) = delete;
  ChromeTraceWriter& operator=(const ChromeTraceWriter&) = delete;

  // Creates/truncates `path` and writes the JSON head. False if the file cannot be opened.
  bool open(const std::string& path);
  bool is_open() const { return file_ != nullptr; }
  // Periodic: empties every ring, writes the events older than the holdback. Returns how many
  // events it wrote.
  size_t drain();
  // Final: empties the rings, writes everything, closes the JSON (valid even if events were
  // dropped; the drop counts go in "otherData"). True if every write succeeded.
  bool close();

  uint64_t events_written() const { return events_written_; }
  uint64_t dropped() const { return tracer_.dropped_total(); }

 private:
  struct Flow {
    uint16_t origin_name_id;
    bool ended;
    int64_t last_ts_ns;
  };
  void pop_all();
  size_t write_before(int64_t cutoff_ns);
  void write_new_track_names();
  void write_event(const Event& e);
  void write_flow(const Event& e, char phase, uint16_t flow_name_id);
  void begin_record();
  void append_ts(const char* key, int64_t ns);
  const std::string& quoted_name(uint16_t name_id);
  void flush_chunk(bool force);

  Tracer& tracer_;
  int64_t holdback_ns_;
  std::FILE* file_ = nullptr;
  bool ok_ = true;
  bool first_record_ = true;
  size_t tracks_named_ = 0;
  uint64_t events_written_ = 0;
  std::vector<Event> scratch_;
  std::vector<Event> pending_;
  std::unordered_map<uint64_t, Flow> flows_;
  std::unordered_map<uint16_t, std::string> quoted_;
  std::string out_;
};

}  // namespace swiftlet::trace
