// SPDX-License-Identifier: Apache-2.0
// What `--record` and `--trace` add to a run, the same for `swiftlet sim` and `swiftlet run`:
// DIR/log.mcap (the recorder, with the run's configuration on /config so `swiftlet replay` needs
// nothing but the log) and DIR/trace.json (Chrome trace events: the tracer, its writer task).
#pragma once
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/channel.hpp"
#include "core/recorder.hpp"
#include "core/runtime.hpp"
#include "core/trace/chrome_trace_writer.hpp"
#include "core/trace/trace_writer_task.hpp"
#include "core/trace/tracer.hpp"

namespace swiftlet::cli {

class RunOutputs {
 public:
  // Opens what was asked for in `dir`; false + error if a file cannot be written.
  bool open(const std::string& dir, bool record, bool trace, std::string& error);
  Recorder* recorder() const { return recorder_.get(); }
  void write_config(const nlohmann::json& config);
  // The real-time run's release time on CLOCK_MONOTONIC (/clock, at log time 0): log time t is
  // the machine's monotonic epoch + t (RealtimeRuntime::on_release).
  void write_clock(int64_t monotonic_epoch_ns);
  // The tracer and its writer task on `runtime` (nothing without --trace). Wiring time.
  void attach(RuntimeBase& runtime);
  // After the run: closes both (an incomplete file is logged), adds the recorder's channels to
  // `channels` for the summary.
  void close(std::vector<const ChannelBase*>& channels);
  // summary.json's "trace" block, null without --trace.
  nlohmann::json trace_summary() const;

 private:
  std::string dir_;
  std::unique_ptr<Recorder> recorder_;
  std::unique_ptr<trace::Tracer> tracer_;
  std::unique_ptr<trace::ChromeTraceWriter> trace_writer_;
  std::unique_ptr<trace::TraceWriterTask> trace_task_;
};

}  // namespace swiftlet::cli
